#include <flotsam/io/run_log.h>

#include <iostream>
#include <streambuf>

namespace flotsam::io
{
  // A stream buffer that passes every character on to the stream's own
  // buffer and to the log (the memory, then the file).
  class RunLog::Tee : public std::streambuf
  {
  public:
    Tee(std::ostream &stream, RunLog &log)
      : stream(stream)
      , screen(stream.rdbuf())
      , log(log)
    {
      stream.rdbuf(this);
    }
    ~Tee() override
    {
      stream.rdbuf(screen);
    }

  protected:
    int_type
    overflow(const int_type c) override
    {
      if (traits_type::eq_int_type(c, traits_type::eof()))
        return traits_type::not_eof(c);
      const char ch = traits_type::to_char_type(c);
      record(&ch, 1);
      return screen->sputc(ch);
    }
    std::streamsize
    xsputn(const char *s, const std::streamsize n) override
    {
      record(s, n);
      return screen->sputn(s, n);
    }
    int
    sync() override
    {
      if (log.file.is_open())
        log.file.flush();
      return screen->pubsync();
    }

  private:
    void
    record(const char *s, const std::streamsize n)
    {
      if (log.file.is_open())
        log.file.write(s, n);
      else
        log.kept.append(s, n);
    }

    std::ostream   &stream;
    std::streambuf *screen;
    RunLog         &log;
  };

  RunLog::RunLog()
    : out(std::make_unique<Tee>(std::cout, *this))
    , err(std::make_unique<Tee>(std::cerr, *this))
  {}

  RunLog::~RunLog() = default;

  bool
  RunLog::open(const std::string &name, const bool append)
  {
    file.open(name, append ? std::ios::app : std::ios::trunc);
    if (!file)
      return false;
    file << kept;
    kept.clear();
    file.flush();
    return bool(file);
  }
} // namespace flotsam::io
