#pragma once
// A progress bar for long work: drawn on stderr only when stderr is a terminal, so that logs
// and pipes stay clean.
#include <string>

namespace hevsim::report {

class Progress {
 public:
  Progress(std::string what, int total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void step(const std::string& label);  // a unit starts: the previous ones are done
  void done();
  bool on_terminal() const { return tty_; }

 private:
  void draw() const;
  std::string what_, label_;
  int total_, done_ = 0;
  bool tty_, finished_ = false;
};

}  // namespace hevsim::report
