/* feedcov image front end: parallel loops on threads of the call's own (parallel.hpp).
 * GPL-3.0-or-later. */
#include "kernel/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace fc_img
{

namespace
{
thread_local int budget = 1;
}

thread_budget::thread_budget(int threads) : prev_(budget)
{
    budget = std::max(1, threads);
}

thread_budget::~thread_budget()
{
    budget = prev_;
}

int thread_budget::current()
{
    return budget;
}

void parallel_ranges(const cv::Range &r, const std::function<void(const cv::Range &)> &body)
{
    const int n = r.end - r.start;
    if (n <= 0)
        return;
    const int nt = std::min(thread_budget::current(), n);
    if (nt <= 1) {
        body(r);
        return;
    }
    /* about 16 pieces per thread, taken in turn: uneven pieces even out */
    const int pieces = std::min(n, 16 * nt);
    std::atomic<int> next{0};
    std::atomic<bool> stop{false};
    std::exception_ptr first;
    std::mutex m;
    auto work = [&] {
        for (int k; !stop && (k = next.fetch_add(1)) < pieces;) {
            const int a = r.start + (int)((long long)n * k / pieces),
                      e = r.start + (int)((long long)n * (k + 1) / pieces);
            try {
                body(cv::Range(a, e));
            } catch (...) {
                std::lock_guard<std::mutex> g(m);
                if (!first)
                    first = std::current_exception();
                stop = true;
            }
        }
    };
    std::vector<std::thread> pool;
    try {
        for (int t = 1; t < nt; t++)
            pool.emplace_back(work);
    } catch (const std::system_error &) {
        /* fewer threads than asked: those started and this one share the pieces */
    }
    work();
    for (std::thread &t : pool)
        t.join();
    if (first)
        std::rethrow_exception(first);
}

} // namespace fc_img
