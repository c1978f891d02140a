// The threads a study command runs its cases (or an optimizer's runs) on, while the calling
// thread reports their progress. Internal to study/.
#pragma once

#include <functional>

namespace hpsim::study_detail {

// Runs `worker` on `threads` threads at once (on fewer when the system gives no more; throws
// std::system_error when it gives none) and calls `report` on this thread every 250 ms until
// every worker has returned. `worker` must not throw: it keeps its own failures.
void run_on_threads(int threads, const std::function<void()>& worker,
                    const std::function<void()>& report);

}  // namespace hpsim::study_detail
