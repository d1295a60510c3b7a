/* feedcov image front end: internal declarations (C++ only). GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_IMPL_HPP
#define FEEDCOV_IMAGE_IMPL_HPP

#include <new>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"

namespace fc_img
{

constexpr double PI = 3.14159265358979323846;

/* Big-endian 16- and 32-bit fields of file headers (PNG, JPEG, TIFF "MM"). */
inline unsigned be16(const unsigned char *p)
{
    return (unsigned)p[0] << 8 | p[1];
}
inline unsigned long be32(const unsigned char *p)
{
    return (unsigned long)p[0] << 24 | (unsigned long)p[1] << 16 | (unsigned long)p[2] << 8 | p[3];
}

/* A read-only view of bytes (a file's contents): what the decoders take. */
struct bytes {
    const unsigned char *p = nullptr;
    size_t n = 0;
    bytes() = default;
    bytes(const unsigned char *data, size_t size) : p(data), n(size) {}
    bytes(const std::vector<unsigned char> &v) : p(v.data()), n(v.size()) {} /* NOLINT */
    const unsigned char *data() const
    {
        return p;
    }
    size_t size() const
    {
        return n;
    }
    bool empty() const
    {
        return n == 0;
    }
    const unsigned char &operator[](size_t i) const
    {
        return p[i];
    }
};

/* A whole file's contents, read into memory that large files get on transparent huge
 * pages (fewer page faults; mapping the file instead would crash on SIGBUS if it were cut
 * short while being read). Throws FC_EIO naming the file, FC_ENOMEM. Not copyable. */
class file_bytes
{
  public:
    explicit file_bytes(const std::string &path);
    ~file_bytes();
    file_bytes(const file_bytes &) = delete;
    file_bytes &operator=(const file_bytes &) = delete;
    bytes view() const
    {
        return bytes(buf_, len_);
    }

  private:
    unsigned char *buf_ = nullptr;
    size_t len_ = 0, cap_ = 0;
    void reserve(size_t n, const std::string &path);
};

/* The caller's options (NULL: the defaults) taken as fc_image_measure_* take them: the
 * fields its size covers, the defaults for the others, checked (throws failure FC_EINVAL);
 * and the threads a measurement with them runs on (api.cpp). */
void take_image_options(const fc_image_options *opt, fc_image_options &o);
int threads_for(const fc_image_options &o);

/* Thrown inside the module, caught at the C boundary. */
struct failure {
    fc_status status;
    std::string msg;
};

/* How much coarser a JPEG stores its chroma than its luma, across (h) and down (v): 2 and
 * 2 for 4:2:0, 2 and 1 for 4:2:2, 1 and 1 for 4:4:4 and for files without luma and chroma
 * (grey, RGB, CMYK) or whose header libjpeg cannot read (the decoder reports those). */
struct chroma_sampling {
    int h = 1, v = 1;
};

/* Decodes an encoded image (the whole file in buf), checking format, size limit and
 * completeness first. name is used in messages. A JPEG of a megapixel or more is decoded on
 * `threads` cores (0: OpenCV's thread count): in bands between restart markers where it
 * has them, else in skipping parts where it is sequential. chroma, if
 * not null, gets a JPEG's chroma sampling (1, 1 for other formats). */
cv::Mat decode(bytes buf, const std::string &name, unsigned long long max_pixels, int threads = 1,
               chroma_sampling *chroma = nullptr);

/* A JPEG decoded by libjpeg with its messages kept (jpeg_decode.cpp): pixels as
 * cv::imdecode's (grey, BGR; CMYK and YCCK converted to BGR as OpenCV does); damaged data
 * throw FC_EFORMAT with libjpeg's message, other component counts FC_EUNSUPPORTED. name is
 * used in messages. */
cv::Mat decode_jpeg(const unsigned char *data, size_t n, const std::string &name);

chroma_sampling jpeg_chroma_sampling(const unsigned char *data, size_t n);

/* Decodes the JPEG data (a band cut from a larger file, or the whole file) straight into
 * out: its rows [skip, skip + rows) become out's rows [to, to + rows); the first `from`
 * rows (at most skip) are skipped (jpeg_skip_scanlines: entropy-decoded only), the rest
 * of the first skip decoded and dropped, the rows after skip + rows not decoded. out
 * must have the file's width and channels. false on any error or warning (nothing is
 * thrown). */
bool decode_jpeg_band(const unsigned char *data, size_t n, cv::Mat &out, unsigned skip,
                      unsigned rows, unsigned to, unsigned from = 0);

/* A JPEG with restart markers decoded in horizontal bands on `threads` cores,
 * bit-identical to cv::imdecode (jpeg_rst.cpp); an empty Mat if the file is not one it
 * handles (no restart markers, progressive, ...) or threads < 2. */
cv::Mat decode_jpeg_parallel(bytes buf, int threads);

/* A sequential JPEG without restart markers decoded in `threads` parts on as many cores,
 * bit-identical to decode_jpeg: each part skips the rows above it with
 * jpeg_skip_scanlines (entropy decoding only), decodes two MCU rows of context and then
 * its own rows, the parts sized so that each costs the same (jpeg_decode.cpp). An empty
 * Mat if the file is progressive, has several scans or 4 components, if threads < 2 or
 * the image is too short to cut, and on any error or warning: the caller then decodes
 * serially, which gives the message. */
cv::Mat decode_jpeg_split(const unsigned char *data, size_t n, int threads);

/* A PNG decoded by libpng (png_codec.cpp), pixels and type as cv::imdecode's with
 * IMREAD_UNCHANGED: 8 or 16 bit; grey, BGR or BGRA. Throws FC_EFORMAT with libpng's
 * message on damaged data, FC_ENOMEM. The caller has checked the chunks' CRCs. */
cv::Mat decode_png(const unsigned char *data, size_t n, const std::string &name);

/* An 8- or 16-bit grey, BGR or BGRA image as a PNG file in memory (png_codec.cpp); fast
 * compression. Throws failure. */
std::vector<unsigned char> encode_png(const cv::Mat &m);

/* The first image of a TIFF decoded by libtiff (tiff_decode.cpp), pixels and type as
 * cv::imdecode's with IMREAD_UNCHANGED; libtiff's messages kept. Throws FC_EFORMAT on
 * damaged data, FC_EUNSUPPORTED on sample formats other than 8- and 16-bit integers. */
cv::Mat decode_tiff(const unsigned char *data, size_t n, const std::string &name);

/* Memory for large work arrays: blocks of 1 MB and more mapped on transparent huge
 * pages (alloc.cpp), others from malloc. big_alloc returns nullptr when out of memory;
 * big_free(p, bytes) frees what big_alloc(bytes) returned, given the same size (nullptr
 * is ignored). */
void *big_alloc(size_t bytes);
void big_free(void *p, size_t bytes);

/* A std allocator over big_alloc, for std::vector work arrays of the whole image
 * (samples of it, values per tile), which on ordinary pages would fault in one 4 kB page
 * at a time. */
template <typename T> struct big_allocator {
    using value_type = T;
    big_allocator() = default;
    template <typename U> big_allocator(const big_allocator<U> &) {} /* NOLINT */
    T *allocate(size_t n)
    {
        void *p = big_alloc(n * sizeof(T));
        if (!p)
            throw std::bad_alloc();
        return static_cast<T *>(p);
    }
    void deallocate(T *p, size_t n)
    {
        big_free(p, n * sizeof(T));
    }
    template <typename U> bool operator==(const big_allocator<U> &) const
    {
        return true;
    }
    template <typename U> bool operator!=(const big_allocator<U> &) const
    {
        return false;
    }
};
template <typename T> using big_vector = std::vector<T, big_allocator<T>>;

/* Memory for many small buffers that all live until the same moment (the parts' masks,
 * kept from the blobs stage until they are measured): carved one after another from 2 MB
 * blocks of big_alloc and given back all at once when the pool is destroyed. One by one
 * from malloc, they grew its heap a 4 kB page (and page fault) at a time. Not thread-safe: one pool
 * per thread. take(n) returns 64-byte aligned memory for n bytes, uninitialised, or throws
 * std::bad_alloc; it is the pool's, not the caller's, to free. */
class block_pool
{
  public:
    block_pool() = default;
    ~block_pool();
    block_pool(const block_pool &) = delete;
    block_pool &operator=(const block_pool &) = delete;
    unsigned char *take(size_t n);

  private:
    static const size_t BLOCK = (size_t)2 << 20;
    unsigned char *block(size_t n);                          /* a new block of n bytes, recorded */
    std::vector<std::pair<unsigned char *, size_t>> blocks_; /* every block and its size */
    unsigned char *cur_ = nullptr; /* the BLOCK-sized block being carved */
    size_t used_ = 0;              /* of cur_ */
};

/* The standard normal distribution function, tabulated with cubic Hermite interpolation
 * for |t| < 5 (within 2e-10 of 0.5 erfc(-t / sqrt 2)), erfc beyond (kernel/phi_table.cpp). */
double phi_table(double t);

/* OpenCV's 3x3 chamfer distance transform of three masks at once (kernel/chamfer3.cpp; see
 * there): out[0] the distance to the nearest own != 0 pixel, out[1] to the nearest
 * other != 0 pixel (not computed if other is null), out[2] to the nearest own == 0 pixel;
 * each w x h floats. temp: 3 (w + 2) (h + 2) + 3 w ints. */
void chamfer3(const unsigned char *own, const unsigned char *other, size_t step, int w, int h,
              float *out[3], int *temp);

/* The outer contours of a binary mask's blobs, exactly as cv::findContours(mask, cs,
 * RETR_EXTERNAL, CHAIN_APPROX_NONE) gives them, in its order (kernel/contours.cpp): traced in
 * `bands` horizontal bands (on all of OpenCV's threads), each at least band_rows rows,
 * the blobs across the cuts traced again in a strip around each cut (the strips in
 * parallel too). Serial for masks under min_pixels (the tests and the fuzzer lower both
 * limits). */
void outer_contours(const cv::Mat &mask, std::vector<std::vector<cv::Point>> &cs, int bands,
                    double min_pixels = 4e6, int band_rows = 256);

/* Makes OpenCV allocate large pixel buffers on transparent huge pages (alloc.cpp); once
 * per process, and only if the process uses OpenCV's standard allocator. */
void use_huge_pages();

} // namespace fc_img

#endif
