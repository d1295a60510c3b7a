/* feedcov image front end: large buffers on transparent huge pages.
 * GPL-3.0-or-later.
 *
 * A 24-megapixel photo decodes into 72 MB, and its mask and work images add as much
 * again. Every 4 kB page of them is faulted in on first touch, and one fault of a 2 MB
 * page costs far less than the 512 faults of 4 kB pages it replaces (the figures, from
 * bench_faults: docs/performance.md, Page faults). So every buffer of 1 MB and more is
 * mapped on its own, rounded up to whole 2 MB pages and aligned to them, with
 * madvise(MADV_HUGEPAGE) (advice only), and unmapped when freed. Through malloc the pages
 * would not always be huge: glibc raises its mmap threshold to the size of the last large
 * block freed, and then serves blocks from its heap on 4 kB pages. Buffers under 1 MB come from
 * malloc (posix_memalign, 64-byte alignment, as OpenCV's standard allocator). OpenCV allocates
 * every cv::Mat through its default MatAllocator; the one here is installed once, and only
 * if the process still uses OpenCV's standard allocator, so a program that set its own
 * keeps it. */
#if !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE
#endif
#include <cstdint>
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
            fc_img::big_free(u->origdata, u->size);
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

/* Under AddressSanitizer every buffer comes from malloc, so that overruns of the large
 * ones are caught too. */
#if defined(__SANITIZE_ADDRESS__)
#define FC_MAP_HUGE 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FC_MAP_HUGE 0
#endif
#endif
#if !defined(FC_MAP_HUGE) && defined(__linux__) && defined(MADV_HUGEPAGE)
#define FC_MAP_HUGE 1
#endif
#if !defined(FC_MAP_HUGE)
#define FC_MAP_HUGE 0
#endif

namespace
{
#if FC_MAP_HUGE
const size_t HUGE_PAGE = (size_t)2 << 20;
const size_t MAPPED_MIN = (size_t)1 << 20; /* mapped on huge pages from this size on */
size_t mapped_length(size_t bytes)
{
    return (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
}
#endif
} // namespace

void *big_alloc(size_t bytes)
{
#if FC_MAP_HUGE
    if (bytes >= MAPPED_MIN) {
        const size_t len = mapped_length(bytes);
        if (len < bytes || len > SIZE_MAX - HUGE_PAGE)
            return nullptr;
        /* one huge page more than needed, then the ends cut off so that it is aligned */
        void *m = mmap(nullptr, len + HUGE_PAGE, PROT_READ | PROT_WRITE,
                       MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (m == MAP_FAILED)
            return nullptr;
        const uintptr_t at = (uintptr_t)m, aligned = (at + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
        if (aligned > at)
            munmap(m, aligned - at);
        if (at + HUGE_PAGE > aligned)
            munmap((void *)(aligned + len), at + HUGE_PAGE - aligned);
        madvise((void *)aligned, len, MADV_HUGEPAGE); /* advice only: failure is harmless */
        return (void *)aligned;
    }
#endif
    void *p = nullptr;
    if (posix_memalign(&p, 64, bytes ? bytes : 1) != 0)
        return nullptr;
    return p;
}

void big_free(void *p, size_t bytes)
{
    if (!p)
        return;
#if FC_MAP_HUGE
    if (bytes >= MAPPED_MIN) {
        munmap(p, mapped_length(bytes));
        return;
    }
#endif
    (void)bytes;
    std::free(p);
}

block_pool::~block_pool()
{
    for (auto &b : blocks_)
        big_free(b.first, b.second);
}

unsigned char *block_pool::block(size_t n)
{
    blocks_.reserve(blocks_.size() + 1); /* before allocating: nothing leaks if it throws */
    void *p = big_alloc(n);
    if (!p)
        throw std::bad_alloc();
    blocks_.emplace_back(static_cast<unsigned char *>(p), n);
    return static_cast<unsigned char *>(p);
}

unsigned char *block_pool::take(size_t n)
{
    n = (n + 63) & ~(size_t)63;
    if (n > BLOCK / 4) /* a large one gets a block of its own */
        return block(n);
    if (!cur_ || BLOCK - used_ < n) {
        cur_ = block(BLOCK);
        used_ = 0;
    }
    unsigned char *p = cur_ + used_;
    used_ += n;
    return p;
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
