/* feedcov image front end: large pixel buffers on transparent huge pages.
 * GPL-3.0-or-later.
 *
 * A 24-megapixel photo decodes into 72 MB, and its mask and work images add as much
 * again; every 4 kB page of them is faulted in on first touch, which on a virtual machine
 * was the largest single cost of `feedcov measure` after decoding (15 % of its CPU time,
 * perf). OpenCV allocates every cv::Mat through its default MatAllocator, so one that asks
 * the kernel for transparent huge pages (madvise, advice only) for buffers of 4 MB and more
 * cuts those faults by a factor of 512. It allocates exactly as OpenCV's standard allocator
 * does otherwise (the same steps and sizes, posix_memalign with 64-byte alignment for small
 * buffers). It is installed once, and only if the process still uses OpenCV's standard
 * allocator, so a program that set its own keeps it. */
#if !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE
#endif
#include <cstdlib>
#include <mutex>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "image_impl.hpp"

namespace
{

class huge_page_allocator : public cv::MatAllocator
{
  public:
    cv::UMatData *allocate(int dims, const int *sizes, int type, void *data0, size_t *step,
                           cv::AccessFlag, cv::UMatUsageFlags) const override
    {
        size_t total = CV_ELEM_SIZE(type);
        for (int i = dims - 1; i >= 0; i--) {
            if (step) {
                if (data0 && step[i] != 0 && step[i] != 0x7fffffff) /* not CV_AUTOSTEP */
                    total = step[i];
                else
                    step[i] = total;
            }
            total *= (size_t)sizes[i];
        }
        unsigned char *data = static_cast<unsigned char *>(data0);
        if (!data) {
            data = static_cast<unsigned char *>(alloc(total));
            if (!data)
                throw std::bad_alloc();
        }
        cv::UMatData *u = new cv::UMatData(this);
        u->data = u->origdata = data;
        u->size = total;
        if (data0)
            u->flags |= cv::UMatData::USER_ALLOCATED;
        return u;
    }

    bool allocate(cv::UMatData *u, cv::AccessFlag, cv::UMatUsageFlags) const override
    {
        return u != nullptr;
    }

    void deallocate(cv::UMatData *u) const override
    {
        if (!u)
            return;
        if (!(u->flags & cv::UMatData::USER_ALLOCATED)) {
            std::free(u->origdata);
            u->origdata = nullptr;
        }
        delete u;
    }

  private:
    static void *alloc(size_t bytes)
    {
        return fc_img::big_alloc(bytes);
    }
};

} // namespace

namespace fc_img
{

void *big_alloc(size_t bytes)
{
    void *p = nullptr;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes >= 2 * huge) {
        if (posix_memalign(&p, huge, bytes) != 0)
            return nullptr;
        madvise(p, bytes, MADV_HUGEPAGE); /* advice only: failure is harmless */
        return p;
    }
#endif
    if (posix_memalign(&p, 64, bytes ? bytes : 1) != 0)
        return nullptr;
    return p;
}

void big_free(void *p)
{
    std::free(p);
}

void use_huge_pages()
{
    static std::once_flag once;
    std::call_once(once, [] {
        static huge_page_allocator a; /* lives as long as the process: Mats keep a pointer */
        if (cv::Mat::getDefaultAllocator() == cv::Mat::getStdAllocator())
            cv::Mat::setDefaultAllocator(&a);
    });
}

} // namespace fc_img
