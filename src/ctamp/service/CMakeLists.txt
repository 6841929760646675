ctamp_module(NAME service
  SOURCES rpc.cc dispatcher.cc server.cc transport.cc security.cc
  DEPS ctamp_common nlohmann_json::nlohmann_json Threads::Threads)
ctamp_test(rpc_test DEPS ctamp_service)
ctamp_test(server_test DEPS ctamp_service)
ctamp_test(transport_test DEPS ctamp_service)
ctamp_test(security_test DEPS ctamp_service)
