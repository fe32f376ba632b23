#include <flotsam/core/input_error.h>
#include <flotsam/io/csv_writer.h>

#include <cmath>
#include <iomanip>
#include <algorithm>

namespace flotsam::io
{
  CSVWriter::CSVWriter(const std::string &filename, std::vector<std::string> columns)
    : column_names(std::move(columns))
    , out(filename)
  {
    if (!out)
      throw RunError("cannot open '" + filename + "' for writing");
    for (unsigned int c = 0; c < column_names.size(); ++c)
      out << (c ? "," : "") << column_names[c];
    out << '\n' << std::setprecision(10);
    out.flush();
  }

  void
  CSVWriter::write_row(const std::map<std::string, double> &values)
  {
    for (const auto &[name, value] : values)
      if (std::find(column_names.begin(), column_names.end(), name) ==
          column_names.end())
        throw RunError("internal: CSV column '" + name + "' is not in the header");
    for (unsigned int c = 0; c < column_names.size(); ++c)
      {
        out << (c ? "," : "");
        const auto v = values.find(column_names[c]);
        if (v == values.end() || std::isnan(v->second))
          out << "nan";
        else
          out << v->second;
      }
    out << '\n';
    out.flush();
  }
} // namespace flotsam::io
