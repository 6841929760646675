ctamp_module(NAME service
  SOURCES rpc.cc dispatcher.cc server.cc transport.cc security.cc methods.cc
  DEPS ctamp_common ctamp_problem ctamp_reasoner ctamp_task ctamp_io nlohmann_json::nlohmann_json Threads::Threads)
ctamp_test(rpc_test DEPS ctamp_service)
ctamp_test(server_test DEPS ctamp_service)
ctamp_test(transport_test DEPS ctamp_service)
ctamp_test(security_test DEPS ctamp_service)
ctamp_test(methods_test DEPS ctamp_service)
