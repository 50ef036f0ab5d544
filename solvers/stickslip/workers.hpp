// Independent tasks shared out over worker threads while the calling thread watches: the pattern
// of `sweep` (one simulation per value) and of a region map's atlas lines and columns (one atlas
// per line). Only the calling thread talks to the caller's observer; workers poll a stop flag.
#pragma once

#include <atomic>
#include <functional>

namespace stickslip {

// Runs task(i) for every i in [0, n) on `threads` workers (all hardware threads for 0), each i
// once, in no particular order. task returns whether it ran to the end (a task that saw `stop`
// may give up). Every 50 ms the calling thread asks go_on(done so far); when it says no, or a
// task throws, `stop` is raised and the remaining tasks are not started. The first exception is
// rethrown here once every worker has finished. Returns how many tasks ran to the end.
int run_workers(int n, int threads, const std::function<bool(int i, const std::atomic<bool>& stop)>& task,
                const std::function<bool(int done)>& go_on);

}  // namespace stickslip
