#include <flotsam/io/run_parts.h>

#include <sys/resource.h>

#include <fstream>
#include <iomanip>
#include <sstream>

namespace flotsam::io
{
  double
  process_cpu_seconds()
  {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const auto seconds = [](const timeval &t) { return t.tv_sec + 1e-6 * t.tv_usec; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
  }

  RunPart
  whole_run(const std::vector<RunPart> &parts)
  {
    RunPart all;
    for (unsigned int k = 0; k < parts.size(); ++k)
      {
        all.end_time = parts[k].end_time;
        all.steps += parts[k].steps;
        all.ranks  = k == 0 || parts[k].ranks == all.ranks ? parts[k].ranks : 0;
        all.commit = k == 0 || parts[k].commit == all.commit ? parts[k].commit : "several";
        all.wall_seconds += parts[k].wall_seconds;
        all.cpu_seconds += parts[k].cpu_seconds;
      }
    if (!parts.empty())
      all.start_time = parts.front().start_time;
    return all;
  }

  void
  write_run_parts(const std::string &filename, const std::vector<RunPart> &parts)
  {
    std::ofstream out(filename);
    out << "part,start_time,end_time,steps,ranks,wall_seconds,cpu_seconds,"
           "wall_per_simulated_second,cpu_per_simulated_second,commit\n";
    const auto row = [&out](const std::string &name, const RunPart &p) {
      const double simulated = p.end_time - p.start_time;
      out << name << ',' << std::setprecision(10) << p.start_time << ',' << p.end_time << ','
          << p.steps << ',' << p.ranks << ',' << p.wall_seconds << ',' << p.cpu_seconds << ','
          << std::setprecision(6) << (simulated > 0. ? p.wall_seconds / simulated : 0.) << ','
          << (simulated > 0. ? p.cpu_seconds / simulated : 0.) << ',' << p.commit << '\n';
    };
    for (unsigned int k = 0; k < parts.size(); ++k)
      row(std::to_string(k + 1), parts[k]);
    if (!parts.empty())
      row("all", whole_run(parts));
  }

  std::vector<RunPart>
  read_run_parts(const std::string &filename)
  {
    std::vector<RunPart> parts;
    std::ifstream        in(filename);
    std::string          line;
    std::getline(in, line); // the header
    while (std::getline(in, line))
      {
        std::vector<std::string> fields;
        std::stringstream        s(line);
        for (std::string f; std::getline(s, f, ',');)
          fields.push_back(f);
        if (fields.size() < 10 || fields[0] == "all")
          continue;
        RunPart p;
        try
          {
            p.start_time   = std::stod(fields[1]);
            p.end_time     = std::stod(fields[2]);
            p.steps        = std::stoul(fields[3]);
            p.ranks        = std::stoul(fields[4]);
            p.wall_seconds = std::stod(fields[5]);
            p.cpu_seconds  = std::stod(fields[6]);
          }
        catch (const std::exception &)
          {
            // A damaged record must not stop a resume: it starts anew.
            return {};
          }
        p.commit = fields[9];
        parts.push_back(p);
      }
    return parts;
  }
} // namespace flotsam::io
