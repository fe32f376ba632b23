#include <flotsam/app/application.h>

int
main(int argc, char **argv)
{
  return flotsam::run_application(argc, argv);
}
