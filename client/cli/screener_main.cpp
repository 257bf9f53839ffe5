#include "client/cli.h"

int main(int argc, char** argv) { return screener::client::RunClient(argc, argv); }
