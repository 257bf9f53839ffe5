# screener_api: the v1 wire types of the REST API with their JSON form
# (common/api/v1.h), shared by the server's edge and the client.
screener_library(screener_api
  DEPS screener_common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
