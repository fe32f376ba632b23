namespace flotsam { int run_application(int, char **) { return 0; } }
