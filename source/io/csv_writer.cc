#include <flotsam/core/input_error.h>
#include <flotsam/io/csv_writer.h>

#include <cmath>
#include <filesystem>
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

  CSVWriter::CSVWriter(const std::string       &filename,
                       std::vector<std::string> columns,
                       const std::uintmax_t     size)
    : column_names(std::move(columns))
  {
    std::error_code error;
    if (std::filesystem::file_size(filename, error) < size || error)
      throw RunError("cannot resume '" + filename +
                     "': it is shorter than at the checkpoint");
    std::filesystem::resize_file(filename, size);
    out.open(filename, std::ios::app);
    if (!out)
      throw RunError("cannot open '" + filename + "' for writing");
    out << std::setprecision(10);
  }

  std::uintmax_t
  CSVWriter::bytes_written()
  {
    out.flush();
    return static_cast<std::uintmax_t>(out.tellp());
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
