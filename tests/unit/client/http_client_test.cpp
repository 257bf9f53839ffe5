#include "client/http_client.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/unit/client/scripted_server.h"

namespace screener::client {
namespace {

using testing::JsonResponse;
using testing::Reply;
using testing::Request;
using testing::ScriptedServer;

// ---------------------------------------------------------------- URLs

TEST(ParseServerUrlTest, AcceptsHttpAndHttpsWithPorts) {
  auto u = ParseServerUrl("http://127.0.0.1:8080");
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  EXPECT_FALSE(u->tls);
  EXPECT_EQ(u->host, "127.0.0.1");
  EXPECT_EQ(u->port, 8080);
  EXPECT_EQ(u->ToString(), "http://127.0.0.1:8080");

  u = ParseServerUrl("HTTPS://screener.example.org:8443/");
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  EXPECT_TRUE(u->tls);
  EXPECT_EQ(u->host, "screener.example.org");
  EXPECT_EQ(u->port, 8443);
}

TEST(ParseServerUrlTest, DefaultPortsAndIpv6) {
  auto u = ParseServerUrl("http://localhost");
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u->port, 80);
  u = ParseServerUrl("https://localhost");
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u->port, 443);
  u = ParseServerUrl("http://[::1]:9000");
  ASSERT_TRUE(u.ok()) << u.status().ToString();
  EXPECT_EQ(u->host, "::1");
  EXPECT_EQ(u->port, 9000);
  EXPECT_EQ(u->ToString(), "http://[::1]:9000");
}

TEST(ParseServerUrlTest, RefusesEverythingElseWithTheExpectedForm) {
  for (const char* bad :
       {"", "127.0.0.1:8080", "ftp://host:21", "http://", "http://:80",
        "http://host:", "http://host:0", "http://host:65536", "http://host:80x",
        "http://host:80/v1", "http://host:80?x=1", "http://user@host:80", "http://ho st:80",
        "http://::1:80", "http://[::1", "http://[::1]x", "http://host:123456", "http//host:80"}) {
    auto u = ParseServerUrl(bad);
    ASSERT_FALSE(u.ok()) << bad;
    EXPECT_EQ(u.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(u.status().message().find("expected http://HOST:PORT or https://HOST:PORT"),
              std::string::npos)
        << u.status().message();
  }
}

// ---------------------------------------------------------------- problems

TEST(ParseProblemTest, ReadsAnRfc9457Document) {
  auto p = ParseProblem(
      R"({"type":"about:blank","title":"Not Found","status":404,"detail":"no session x"})");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->type, "about:blank");
  EXPECT_EQ(p->title, "Not Found");
  EXPECT_EQ(p->status, 404);
  EXPECT_EQ(p->detail, "no session x");
}

TEST(ParseProblemTest, RefusesWhatIsNotAProblem) {
  EXPECT_FALSE(ParseProblem("").has_value());
  EXPECT_FALSE(ParseProblem("<html>bad gateway</html>").has_value());
  EXPECT_FALSE(ParseProblem("[1,2]").has_value());
  EXPECT_FALSE(ParseProblem(R"({"sessions":[]})").has_value());
  EXPECT_FALSE(ParseProblem(R"({"title": 5, "detail": null})").has_value());
  auto only_detail = ParseProblem(R"({"detail":"x","status":"bad"})");
  ASSERT_TRUE(only_detail.has_value());
  EXPECT_EQ(only_detail->status, 0);
}

TEST(ResponseStatusTest, MapsStatusesAndCarriesTheDetail) {
  HttpResponse r;
  r.status = 200;
  EXPECT_TRUE(ResponseStatus(r, "GET /x").ok());
  r.status = 401;
  r.body =
      R"({"type":"about:blank","title":"Unauthorized","status":401,"detail":"unknown or revoked token"})";
  Status s = ResponseStatus(r, "GET /v1/model");
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(s.message(),
            "the server refused the token (401 Unauthorized: unknown or revoked token)");
  r.status = 404;
  r.body = R"({"title":"Not Found","detail":"no session abc"})";
  s = ResponseStatus(r, "GET /v1/sessions/abc");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "GET /v1/sessions/abc: 404 Not Found: no session abc");
  r.status = 409;
  EXPECT_EQ(ResponseStatus(r, "x").code(), StatusCode::kFailedPrecondition);
  r.status = 400;
  EXPECT_EQ(ResponseStatus(r, "x").code(), StatusCode::kInvalidArgument);
  r.status = 503;
  r.body = "upstream down";
  s = ResponseStatus(r, "POST /v1/sessions");
  EXPECT_EQ(s.code(), StatusCode::kIOError);
  EXPECT_EQ(s.message(), "POST /v1/sessions: 503 Service Unavailable");
}

// ---------------------------------------------------------------- transport

std::unique_ptr<HttpClient> MakeClient(const std::string& url, const HttpClientOptions& o = {}) {
  auto u = ParseServerUrl(url);
  EXPECT_TRUE(u.ok());
  auto c = HttpClient::Create(*u, o);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

TEST(HttpClientTest, ReusesOneConnectionAndSendsTheToken) {
  std::vector<std::string> auth, targets, bodies;
  ScriptedServer server([&](const Request& req, int) {
    auth.push_back(std::string(req[testing::http::field::authorization]));
    targets.push_back(std::string(req.target()));
    bodies.push_back(req.body());
    return Reply{JsonResponse(200, R"({"ok":true})")};
  });
  HttpClientOptions o;
  o.bearer_token = "scr_test";
  auto client = MakeClient(server.url(), o);
  for (int i = 0; i < 3; ++i) {
    auto r = client->Send(i == 1 ? "POST" : "GET", "/v1/x?i=" + std::to_string(i),
                          i == 1 ? R"({"a":1})" : "");
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->body, R"({"ok":true})");
    EXPECT_EQ(r->Header("content-type"), "application/json");
  }
  EXPECT_EQ(client->connections_opened(), 1);
  EXPECT_EQ(server.connections(), 1);
  EXPECT_EQ(auth, std::vector<std::string>(3, "Bearer scr_test"));
  EXPECT_EQ(targets[2], "/v1/x?i=2");
  EXPECT_EQ(bodies[1], R"({"a":1})");
}

TEST(HttpClientTest, ResendsOnANewConnectionWhenTheServerDroppedTheIdleOne) {
  ScriptedServer server([&](const Request&, int i) {
    Reply r{JsonResponse(200, "{\"n\":" + std::to_string(i) + "}")};
    r.close_after = (i == 0);  // like a server's idle timeout, without Connection: close
    return r;
  });
  auto client = MakeClient(server.url());
  ASSERT_TRUE(client->Send("GET", "/a").ok());
  auto second = client->Send("POST", "/b", "{}");
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_EQ(second->body, "{\"n\":1}");
  EXPECT_EQ(client->connections_opened(), 2);
  EXPECT_EQ(server.requests(), 2);  // the dropped connection never saw /b
}

TEST(HttpClientTest, HonoursConnectionClose) {
  ScriptedServer server([&](const Request&, int) {
    Reply r{JsonResponse(200, "{}")};
    r.response->keep_alive(false);
    return r;
  });
  auto client = MakeClient(server.url());
  ASSERT_TRUE(client->Send("GET", "/a").ok());
  ASSERT_TRUE(client->Send("GET", "/b").ok());
  EXPECT_EQ(client->connections_opened(), 2);
}

TEST(HttpClientTest, Retries429AfterRetryAfter) {
  ScriptedServer server([&](const Request&, int i) {
    if (i < 2) {
      Reply r{JsonResponse(429, R"({"title":"Too Many Requests","detail":"slow down"})")};
      r.response->set("Retry-After", "2");
      return r;
    }
    return Reply{JsonResponse(200, "{}")};
  });
  std::vector<int> waits;
  HttpClientOptions o;
  o.sleep_ms = [&](int ms) { waits.push_back(ms); };
  auto client = MakeClient(server.url(), o);
  auto r = client->Send("GET", "/v1/questions");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(waits, (std::vector<int>{2000, 2000}));

  o.max_429_retries = 0;
  ScriptedServer always([&](const Request&, int) {
    return Reply{JsonResponse(429, R"({"title":"Too Many Requests","detail":"slow down"})")};
  });
  auto gives_up = MakeClient(always.url(), o);
  auto limited = gives_up->Send("GET", "/v1/questions");
  ASSERT_TRUE(limited.ok());
  EXPECT_EQ(limited->status, 429);
}

TEST(HttpClientTest, TimesOutOnASilentServer) {
  ScriptedServer server([&](const Request&, int) { return Reply{std::nullopt}; });
  HttpClientOptions o;
  o.timeout_ms = 200;
  auto client = MakeClient(server.url(), o);
  auto r = client->Send("GET", "/v1/model");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIOError);
  EXPECT_NE(r.status().message().find("within 200 ms"), std::string::npos) << r.status().message();
}

TEST(HttpClientTest, AnUnreachableServerIsUnavailableWithTheReason) {
  std::uint16_t port;
  {
    testing::net::io_context ioc;
    testing::net::ip::tcp::acceptor a(
        ioc, {testing::net::ip::make_address("127.0.0.1"), 0});  // a port nobody listens on after
    port = a.local_endpoint().port();
  }
  auto client = MakeClient("http://127.0.0.1:" + std::to_string(port));
  auto r = client->Send("GET", "/v1/model");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(r.status().message(),
            "cannot connect to http://127.0.0.1:" + std::to_string(port) + ": Connection refused");
}

TEST(HttpClientTest, RefusesBadOptionsAndTargets) {
  auto u = ParseServerUrl("https://127.0.0.1:1");
  ASSERT_TRUE(u.ok());
  HttpClientOptions o;
  o.ca_file = "/nonexistent/ca.pem";
  auto c = HttpClient::Create(*u, o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("/nonexistent/ca.pem"), std::string::npos);
  o = {};
  o.timeout_ms = 0;
  EXPECT_FALSE(HttpClient::Create(*u, o).ok());
  auto client = MakeClient("http://127.0.0.1:1");
  EXPECT_EQ(client->Send("GET", "v1/model").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(client->Send("FROB", "/").status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener::client
