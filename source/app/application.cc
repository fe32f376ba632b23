#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <flotsam/app/application.h>
#include <flotsam/app/separation_of_run.h>
#include <flotsam/core/input_error.h>
#include <flotsam/simulation/parameters.h>
#include <flotsam/io/run_log.h>
#include <flotsam/simulation/simulation.h>

#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>

namespace flotsam
{
  namespace
  {
    const char *usage =
      "usage: flotsam [--help] [--print-parameters] [--dry-run] [--resume] FILE.prm\n"
      "       flotsam --separation DIR [--from T] [--to T] [--cut RULE]\n"
      "  --help              this text\n"
      "  --print-parameters  every parameter with its default, allowed values\n"
      "                      and documentation (units), then exit\n"
      "  --dry-run           read and check FILE.prm, set up mesh and\n"
      "                      particles, then stop without writing output\n"
      "  --resume            continue the run from the checkpoint in its output\n"
      "                      directory (as 'simulation/resume = true')\n"
      "  --separation DIR    the separation figures (partition curve, cut\n"
      "                      density, Ep) of the run in output folder DIR, from\n"
      "                      its particles.h5 and parameters.prm; writes\n"
      "                      DIR/separation.csv. --from, --to: the time window\n"
      "                      [s] (default: the run's averaging window); --cut:\n"
      "                      median, 'maximum separation' or a height [m]\n"
      "exit status: 0 done, 1 input error, 2 run failed, 3 internal error,\n"
      "  4 stopped before the end time (SIGTERM, SIGINT, maximum wall time)\n"
      "  after writing a checkpoint\n";

    // deal.II's parameter exceptions carry a readable message after their
    // banner; keep only that part.
    std::string
    parameter_error_text(const dealii::ExceptionBase &e)
    {
      std::ostringstream s;
      e.print_info(s);
      std::string text, word;
      std::istringstream words(s.str());
      while (words >> word)
        text += (text.empty() ? "" : " ") + word;
      return text;
    }
  } // namespace

  int
  run_application(int argc, char **argv)
  {
    const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    // From the first line: the run's log.txt (only rank 0 prints).
    std::unique_ptr<io::RunLog> log = root ? std::make_unique<io::RunLog>() : nullptr;

    bool              print_parameters = false, dry_run = false, resume = false;
    std::string       filename;
    SeparationRequest separation;
    bool              separation_only = false;
    for (int a = 1; a < argc; ++a)
      {
        const std::string arg = argv[a];
        const bool        takes_value =
          arg == "--separation" || arg == "--from" || arg == "--to" || arg == "--cut";
        if (takes_value && a + 1 == argc)
          {
            if (root)
              std::cerr << "flotsam: " << arg << " needs a value\n" << usage;
            return 1;
          }
        if (takes_value)
          {
            const std::string value = argv[++a];
            try
              {
                if (arg == "--separation")
                  {
                    separation.directory = value;
                    separation_only      = true;
                  }
                else if (arg == "--cut")
                  separation.cut = value;
                else
                  {
                    std::size_t  used = 0;
                    const double t    = std::stod(value, &used);
                    if (used != value.size())
                      throw std::invalid_argument(value);
                    (arg == "--from" ? separation.window_start : separation.window_end) = t;
                  }
              }
            catch (const std::exception &)
              {
                if (root)
                  std::cerr << "flotsam: " << arg << " needs a time in s, not '" << value
                            << "'\n";
                return 1;
              }
            continue;
          }
        if (arg == "--help" || arg == "-h")
          {
            if (root)
              std::cout << usage;
            return 0;
          }
        else if (arg == "--print-parameters")
          print_parameters = true;
        else if (arg == "--dry-run")
          dry_run = true;
        else if (arg == "--resume")
          resume = true;
        else if (!arg.empty() && arg[0] == '-')
          {
            if (root)
              std::cerr << "flotsam: unknown option '" << arg << "'\n" << usage;
            return 1;
          }
        else if (filename.empty())
          filename = arg;
        else
          {
            if (root)
              std::cerr << "flotsam: more than one parameter file given\n" << usage;
            return 1;
          }
      }

    if (!separation_only && (separation.window_start || separation.window_end ||
                             !separation.cut.empty()))
      {
        if (root)
          std::cerr << "flotsam: --from, --to and --cut go with --separation\n" << usage;
        return 1;
      }
    if (separation_only)
      {
        if (!filename.empty())
          {
            if (root)
              std::cerr << "flotsam: --separation takes an output folder, no parameter file\n"
                        << usage;
            return 1;
          }
        try
          {
            if (root)
              separation_of_run(separation);
          }
        catch (const InputError &e)
          {
            std::cerr << "flotsam: error in --separation " << separation.directory << ": "
                      << e.what() << std::endl;
            return 1;
          }
        catch (const dealii::ExceptionBase &e)
          {
            std::cerr << "flotsam: error in --separation " << separation.directory << ": "
                      << parameter_error_text(e) << std::endl;
            return 1;
          }
        catch (const std::exception &e)
          {
            std::cerr << "flotsam: --separation " << separation.directory
                      << " failed: " << e.what() << std::endl;
            return 2;
          }
        return 0;
      }

    dealii::ParameterHandler prm;
    Parameters::declare_parameters(prm);
    if (print_parameters)
      {
        if (root)
          {
            // Defaults with documentation (a valid parameter file), then the
            // allowed values of every entry.
            using PH = dealii::ParameterHandler;
            prm.print_parameters(std::cout,
                                 PH::OutputStyle(PH::PRM | PH::KeepDeclarationOrder));
            std::cout << "\n# Allowed values\n";
            prm.print_parameters(std::cout,
                                 PH::OutputStyle(PH::Description |
                                                 PH::KeepDeclarationOrder));
          }
        return 0;
      }
    if (filename.empty())
      {
        if (root)
          std::cerr << "flotsam: no parameter file given\n" << usage;
        return 1;
      }

    const auto report = [&](const std::string &what) {
      if (root)
        std::cerr << "flotsam: error in " << filename << ": " << what << std::endl;
      return 1;
    };

    Parameters parameters;
    RunRecord  record;
    try
      {
        std::ifstream input(filename);
        if (!input)
          return report("cannot open the file");
        record.input_text.assign(std::istreambuf_iterator<char>(input),
                                 std::istreambuf_iterator<char>());
        prm.parse_input(filename);
        parameters.parse_parameters(prm);
        parameters.control.resume = parameters.control.resume || resume;
        if (resume)
          {
            prm.enter_subsection("simulation");
            prm.set("resume", "true");
            prm.leave_subsection();
          }
        std::ostringstream used;
        used << "# Every entry of " << filename
             << " with the value this run used, defaults included.\n";
        prm.print_parameters(used, dealii::ParameterHandler::OutputStyle(
                                     dealii::ParameterHandler::ShortPRM |
                                     dealii::ParameterHandler::KeepDeclarationOrder));
        record.parameters_used = used.str();
        record.log             = log.get();
      }
    catch (const InputError &e)
      {
        return report(e.what());
      }
    catch (const dealii::ExceptionBase &e)
      {
        return report(parameter_error_text(e));
      }

    try
      {
        if (!run_simulation(parameters, dry_run, record))
          return 4;
      }
    catch (const InputError &e)
      {
        return report(e.what());
      }
    catch (const RunError &e)
      {
        if (root)
          std::cerr << "flotsam: run stopped: " << e.what() << std::endl;
        return 2;
      }
    catch (const std::exception &e)
      {
        if (root)
          std::cerr << "flotsam: internal error: " << e.what() << std::endl;
        return 3;
      }
    return 0;
  }
} // namespace flotsam
