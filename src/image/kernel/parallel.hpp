/* feedcov image front end: parallel loops on threads of the call's own.
 * GPL-3.0-or-later.
 *
 * OpenCV's parallel_for_ runs on OpenCV's pool, whose size is process-wide: a library
 * that set it per call would race with every other user of OpenCV in the process. The
 * front end's loops run here instead, on as many threads as the calling measurement was
 * given (thread_budget, set by the measurement's entry point for its own thread). */
#ifndef FEEDCOV_IMAGE_KERNEL_PARALLEL_HPP
#define FEEDCOV_IMAGE_KERNEL_PARALLEL_HPP

#include <functional>

#include <opencv2/core.hpp>

namespace fc_img
{

/* Sets the calling thread's budget for parallel_ranges for its lifetime, and restores the
 * previous one (1: serial, the default of every thread, so that a loop nested inside a
 * worker runs serially). */
class thread_budget
{
  public:
    explicit thread_budget(int threads);
    ~thread_budget();
    thread_budget(const thread_budget &) = delete;
    thread_budget &operator=(const thread_budget &) = delete;
    static int current();

  private:
    int prev_;
};

/* Calls body on sub-ranges covering r, each index once, on up to thread_budget::current()
 * threads (the caller's among them); returns when all are done. The first exception a
 * body throws is rethrown here once every thread has stopped. */
void parallel_ranges(const cv::Range &r, const std::function<void(const cv::Range &)> &body);

} // namespace fc_img

#endif
