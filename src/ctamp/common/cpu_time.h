#pragma once

// CPU time of the calling thread, for measurements on a machine that other work shares: unlike
// wall time it does not count the time the thread waits for a core.

namespace ctamp {

/// Seconds of CPU the calling thread has used since it started (POSIX
/// CLOCK_THREAD_CPUTIME_ID); differences of two calls on one thread measure the work between
/// them. 0 where the clock is unavailable.
double ThreadCpuSeconds();

}  // namespace ctamp
