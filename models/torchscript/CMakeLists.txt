# screener_torchscript: the TorchScript encoder (libtorch).
screener_library(screener_torchscript
  DEPS screener_text
  PRIVATE_DEPS ${TORCH_LIBRARIES})
