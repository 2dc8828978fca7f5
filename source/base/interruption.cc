/**
 * @file
 * Signal flags and fault injection (base/interruption.h).
 */

#include <thrombosim/base/interruption.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

namespace thrombosim
{
  namespace
  {
    volatile std::sig_atomic_t received = 0;

    extern "C" void
    on_signal(const int sig)
    {
      if (received != 0)
        _exit(128 + sig); // the second signal: at once (async-signal-safe)
      received = sig;
    }
  } // namespace

  void
  install_signal_handlers()
  {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART; // a write(2) in progress is resumed, not failed with EINTR
    for (const int sig : {SIGINT, SIGTERM, SIGUSR1})
      sigaction(sig, &sa, nullptr);
  }

  int
  pending_signal()
  {
    return received;
  }

  void
  fault_site(const char *site)
  {
    static const char *spec = std::getenv("THROMBOSIM_FAULT");
    if (spec == nullptr)
      return;
    static long       passes = 0;
    const std::string s(spec);
    const auto        colon = s.find(':');
    const std::string name  = s.substr(0, colon);
    const long        at    = colon == std::string::npos ? 1 : std::atol(s.c_str() + colon + 1);
    if (name != site)
      return;
    if (++passes == at)
      {
        std::raise(SIGKILL);
        _exit(137); // not reached
      }
  }
} // namespace thrombosim
