// InterruptGuard: Ctrl-C for long work (zoo/trainer.h).
#include <atomic>
#include <csignal>

#include "zoo/trainer.h"

namespace zoo {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
std::atomic<int> g_guards{0};
struct sigaction g_previous;

void on_sigint(int) {
  g_interrupted = 1;
  ::sigaction(SIGINT, &g_previous, nullptr);  // a second Ctrl-C stops at once
}
}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_guards++ == 0) {
    struct sigaction action {};
    action.sa_handler = on_sigint;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &g_previous);
  }
}
InterruptGuard::~InterruptGuard() {
  if (--g_guards == 0) ::sigaction(SIGINT, &g_previous, nullptr);
}
bool InterruptGuard::requested() {
  return g_interrupted != 0;
}
void InterruptGuard::request() {
  g_interrupted = 1;
}
void InterruptGuard::clear() {
  g_interrupted = 0;
}

}  // namespace zoo
