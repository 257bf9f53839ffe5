#include "models/tools/lab_cli.h"

int main(int argc, char** argv) { return screener::RunLab(argc, argv); }
