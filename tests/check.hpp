/* feedcov tests: the check and the pixel comparison the C++ tests share. GPL-3.0-or-later.
 * check(ok, what) counts a check and prints "FAIL what" when it fails; finish(name)
 * prints the counts and gives the exit status. */
#ifndef FEEDCOV_TESTS_CHECK_HPP
#define FEEDCOV_TESTS_CHECK_HPP

#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

namespace fc_test
{

inline int passed, failed;

inline void check(bool ok, const std::string &what)
{
    if (ok)
        passed++;
    else {
        failed++;
        std::printf("FAIL %s\n", what.c_str());
    }
}

/* Same size, type and every sample. */
inline bool same(const cv::Mat &a, const cv::Mat &b)
{
    return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

inline int finish(const char *name)
{
    std::printf("%s: %d passed, %d failed\n", name, passed, failed);
    return failed ? 1 : 0;
}

} // namespace fc_test

#endif
