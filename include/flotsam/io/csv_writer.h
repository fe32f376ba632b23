#ifndef flotsam_io_csv_writer_h
#define flotsam_io_csv_writer_h

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace flotsam::io
{
  // A CSV file with a fixed header; each row gives values by column name,
  // and columns without a value are written as 'nan' so that every run has
  // the same layout. Only the process that owns it writes (rank 0).
  class CSVWriter
  {
  public:
    CSVWriter(const std::string &filename, std::vector<std::string> columns);
    // Continues a file written by an earlier run, cut back to its first
    // 'size' bytes (what bytes_written() said at a checkpoint).
    CSVWriter(const std::string        &filename,
              std::vector<std::string>  columns,
              std::uintmax_t            size);

    std::uintmax_t
    bytes_written();

    void
    write_row(const std::map<std::string, double> &values);

    const std::vector<std::string> &
    columns() const
    {
      return column_names;
    }

  private:
    std::vector<std::string> column_names;
    std::ofstream            out;
  };
} // namespace flotsam::io

#endif
