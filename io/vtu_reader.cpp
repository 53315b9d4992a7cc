#include "io/vtu_reader.hpp"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "engine/errors.hpp"
#include "io/vtu_screen.hpp"

namespace fs = std::filesystem;

namespace densa::io {
namespace {

// Collects VTK error events so a bad file becomes one InputError instead of stderr noise.
class ErrorCapture : public vtkCommand {
 public:
  static ErrorCapture* New() { return new ErrorCapture; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    if (message.empty() && call_data) message = static_cast<const char*>(call_data);
    failed = true;
  }
  bool failed = false;
  std::string message;
};

void require_readable(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError("cannot read " + file.string() + ": no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read " + file.string());
  // VTK's XML parser would report garbage on stderr before we could; catch the obvious case.
  char head[64] = {};
  in.read(head, sizeof head - 1);
  if (std::string(head).find('<') == std::string::npos) {
    throw InputError("cannot read " + file.string() + ": not a VTK XML file");
  }
  // VTK 9.1 trusts the declared array types and sizes (a damaged file can make it crash or
  // allocate terabytes; io/vtu_screen.hpp): screen the whole file first.
  in.clear();
  in.seekg(0);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  screen_vtu(text, file.string());
}

// Runs `reader` on `file` with its errors going to `errors` instead of stderr.
void parse(vtkXMLUnstructuredGridReader* reader, ErrorCapture* errors, const fs::path& file) {
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(file.c_str());
  reader->Update();
}

// VTK 9.1's XML reader trusts the file: the fuzzers keep finding inputs that pass every check
// of io/vtu_screen and still crash it (null dereferences, std::terminate from inside the
// parser; docs/reliability.md). So the file is parsed first in a forked child with no output;
// only a child that finishes cleanly lets this process parse it. A crash, an abort or a parse
// that takes longer than `limit` becomes "false". (Without fork(), the screen alone stands.)
bool parses_in_a_probe(const fs::path& file, std::chrono::seconds limit) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return true;
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
    // The child ends here whatever VTK does: an exception out of the parser (std::length_error
    // on some files) must not unwind into the parent's code and run it in this process.
    int code = 0;
    try {
      vtkNew<vtkXMLUnstructuredGridReader> reader;
      vtkNew<ErrorCapture> errors;
      parse(reader, errors, file);
    } catch (...) {
      code = 1;
    }
    _exit(code);  // no destructors, no atexit handlers of the parent's state
  }
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (done < 0) return true;  // not our child any more (a SIGCHLD handler reaped it)
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& file) {
  require_readable(file);
  if (!parses_in_a_probe(file, std::chrono::seconds(60)))
    throw InputError("cannot read " + file.string() +
                     ": VTK's reader crashes on it (damaged or not written by densa or ParaView)");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkNew<ErrorCapture> errors;
  parse(reader, errors, file);
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (errors->failed || !grid) {
    std::string why = errors->message;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw InputError("cannot read " + file.string() + " as a VTK unstructured grid" +
                     (why.empty() ? std::string() : ": " + why));
  }
  return vtkSmartPointer<vtkUnstructuredGrid>(grid);
}

std::optional<double> field_value(vtkUnstructuredGrid& grid, const char* name) {
  vtkFieldData* fd = grid.GetFieldData();
  vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
  if (!a || a->GetNumberOfTuples() < 1) return std::nullopt;
  return a->GetComponent(0, 0);
}

}  // namespace densa::io
