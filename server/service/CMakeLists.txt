# screener_service: the screening service, screener-server's core without
# HTTP or JSON (server/service/screening_service.h).
screener_library(screener_service
  DEPS screener_api screener_store screener_runtime screener_common)
