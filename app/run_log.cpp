#include "app/run_log.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <iostream>
#include <streambuf>

#include "engine/errors.hpp"

namespace densa::app {

// A stream buffer that writes to the console stream and to the log file, clearing the progress
// line before the first character it passes to the console.
class RunLog::Tee : public std::streambuf {
 public:
  Tee(RunLog& log, std::ostream& console) : log_(log), console_(console) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    log_.clear_progress();
    console_.write(s, n);
    log_.file_.write(s, n);
    return n;
  }
  int sync() override {
    console_.flush();
    log_.file_.flush();
    return 0;
  }

 private:
  RunLog& log_;
  std::ostream& console_;
};

RunLog::RunLog(const std::filesystem::path& file, bool append)
    : file_(file, append ? std::ios::app : std::ios::trunc),
      terminal_(::isatty(STDOUT_FILENO) == 1) {
  if (!file_) throw InputError(fmt::format("cannot write '{}'", file.string()));
  out_buf_ = std::make_unique<Tee>(*this, std::cout);
  err_buf_ = std::make_unique<Tee>(*this, std::cerr);
  out_ = std::make_unique<std::ostream>(out_buf_.get());
  err_ = std::make_unique<std::ostream>(err_buf_.get());
}

RunLog::~RunLog() {
  clear_progress();
  out_->flush();
  err_->flush();
}

std::ostream& RunLog::out() { return *out_; }
std::ostream& RunLog::err() { return *err_; }

void RunLog::record(const std::string& text) {
  file_ << text;
  file_.flush();
}

void RunLog::show_progress(const std::string& line) {
  if (!terminal_) return;
  std::cout << '\r' << line << "\x1b[K" << std::flush;
  progress_shown_ = true;
}

void RunLog::clear_progress() {
  if (!progress_shown_) return;
  progress_shown_ = false;
  std::cout << "\r\x1b[K" << std::flush;
}

}  // namespace densa::app
