# Screener's server image, in two stages. Build from the repository root:
#   docker build -f docker/Dockerfile -t screener .
#   docker run -d -p 127.0.0.1:8080:8080 -v screener-data:/data screener
# (README.md, "Container"; docs/server.md, "Publishing the server").

# --- build: the toolchain and -dev packages, installed by scripts/build
# itself (its package list is the one source, so the two cannot drift).
FROM debian:bookworm AS build
ARG SCREENER_GIT_COMMIT=unknown
RUN apt-get update -q \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
       ca-certificates \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/screener
COPY . .
# No tests or benchmarks in the image; the commit comes from the build
# argument (.git is not copied).
RUN scripts/build -DSCREENER_BUILD_TESTS=OFF -DSCREENER_BUILD_BENCHMARKS=OFF \
      -DSCREENER_GIT_COMMIT="${SCREENER_GIT_COMMIT}" \
    && rm -rf /var/lib/apt/lists/*

# --- runtime: only the shared libraries the binaries load, the three
# binaries, schema/ and the page, run by a user without privileges.
FROM debian:bookworm-slim AS runtime
RUN apt-get update -q \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
       libtorch1.13 libopenblas0-pthread libfasttext0 liblinear4 libspdlog1.10 libfmt9 \
       libboost-system1.74.0 libsqlite3-0 libjemalloc2 libssl3 ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin screener \
    && mkdir -p /data && chown screener:screener /data
# The binaries look for schema/ and the page where the build tree had them.
COPY --from=build /opt/screener/build/bin/screener-server /opt/screener/build/bin/screener-lab \
     /opt/screener/build/bin/screener /opt/screener/build/bin/
COPY --from=build /opt/screener/build/lib/screener /opt/screener/build/lib/screener
COPY --from=build /opt/screener/build/web /opt/screener/build/web
COPY --from=build /opt/screener/schema /opt/screener/schema
COPY docker/entrypoint.sh /opt/screener/entrypoint.sh
ENV SCREENER_DATA=/data SCREENER_BIN=/opt/screener/build/bin SCREENER_LISTEN=0.0.0.0:8080
USER screener
VOLUME /data
EXPOSE 8080
# /readyz over bash's /dev/tcp (no curl in the image). The first start
# trains the bundle for minutes: 60 retries 30 s apart keep it from being
# called unhealthy meanwhile (--start-period would say it better, but
# dockerfilelint 1.8 rejects that option: its option pattern stops at '-').
HEALTHCHECK --interval=30s --timeout=5s --retries=60 \
  CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /readyz HTTP/1.0\\r\\n\\r\\n' >&3 && head -c 12 <&3 | grep -q ' 200'"]
ENTRYPOINT ["/opt/screener/entrypoint.sh"]
