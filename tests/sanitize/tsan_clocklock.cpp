/// TSan builds only (cmake/Sanitizers.cmake links this into every target): gcc 12's libtsan
/// intercepts pthread_mutex_timedlock but not pthread_mutex_clocklock, which libstdc++'s
/// timed mutexes call with a steady-clock deadline and which Fast DDS (built without TSan)
/// uses for its writer and reader mutexes. Unseen, such a lock makes TSan report "unlock of an
/// unlocked mutex" on every unlock and miss the happens-before edges the mutex gives. This
/// definition takes precedence over glibc's for the whole process and forwards to the
/// intercepted pthread_mutex_timedlock with the deadline carried over to CLOCK_REALTIME.

#include <pthread.h>
#include <time.h>

namespace {
constexpr long long kNsPerS = 1000000000LL;

long long toNs(const timespec& t) { return static_cast<long long>(t.tv_sec) * kNsPerS + t.tv_nsec; }
}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const timespec* deadline) noexcept {
  if (clock == CLOCK_REALTIME) {
    return pthread_mutex_timedlock(mutex, deadline);
  }
  timespec now_clock{};
  timespec now_real{};
  clock_gettime(clock, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  const long long real_ns = toNs(now_real) + (toNs(*deadline) - toNs(now_clock));
  const timespec real_deadline{static_cast<time_t>(real_ns / kNsPerS),
                               static_cast<long>(real_ns % kNsPerS)};
  return pthread_mutex_timedlock(mutex, &real_deadline);
}
