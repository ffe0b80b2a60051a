// drillbond: bond-graph models of drillstring vibration from XML, on the command line.
#include "app/cli.h"

int main(int argc, char** argv) { return drillbond::app::run_cli(argc, argv); }
