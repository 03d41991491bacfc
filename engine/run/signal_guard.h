// SIGINT and SIGTERM while a run goes on: the handler only records the signal, the loop checks it between
// steps and stops with a checkpoint. The handlers the process had before are put back when the guard goes.
#pragma once
#include <atomic>
#include <csignal>

namespace thicket {

class SignalGuard {
 public:
  SignalGuard() {
    received() = 0;
    struct sigaction a {};
    a.sa_handler = &SignalGuard::onSignal;
    sigemptyset(&a.sa_mask);
    sigaction(SIGINT, &a, &previousInt_);
    sigaction(SIGTERM, &a, &previousTerm_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &previousInt_, nullptr);
    sigaction(SIGTERM, &previousTerm_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // The signal received since the guard was made (0: none).
  static int signal() { return received().load(); }

 private:
  static std::atomic<int>& received() {
    static std::atomic<int> sig{0};
    return sig;
  }
  static void onSignal(int sig) { received() = sig; }
  struct sigaction previousInt_ {}, previousTerm_ {};
};

}  // namespace thicket
