#include "server/server_cli.h"

int main(int argc, char** argv) { return screener::server::RunServerCli(argc, argv); }
