// The console of `densa run` and `densa resume`, and its copy DIR/log.txt: what the run prints
// on stdout and stderr also goes into the file (appended to by a resume), except the progress
// line of a terminal, which is rewritten in place ("\r") and would only clutter the file.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>

namespace densa::app {

class RunLog {
 public:
  // Opens `file` (appending when `append`); throws InputError if it cannot.
  RunLog(const std::filesystem::path& file, bool append);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  std::ostream& out();  // stdout and the file
  std::ostream& err();  // stderr and the file
  // Text the console already shows (printed before the file was opened): the file only.
  void record(const std::string& text);

  // Whether stdout is a terminal (isatty).
  bool terminal() const { return terminal_; }
  // On a terminal: replaces the progress line with `line`; anything printed next clears it
  // first. Does nothing when stdout is not a terminal.
  void show_progress(const std::string& line);

 private:
  class Tee;
  std::ofstream file_;
  bool terminal_ = false;
  bool progress_shown_ = false;
  std::unique_ptr<Tee> out_buf_, err_buf_;
  std::unique_ptr<std::ostream> out_, err_;
  void clear_progress();
};

}  // namespace densa::app
