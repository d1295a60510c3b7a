/* feedcov image front end: reading and checking image files. GPL-3.0-or-later.
 *
 * The header is parsed here, before any decoder sees the data, so that the size limit is
 * enforced before any pixel buffer is allocated and a truncated file is refused
 * instead of being decoded into a partly grey picture. Each format is then decoded by its
 * own library directly (libjpeg, libpng, libtiff), not through OpenCV's imgcodecs, whose
 * hundred-odd dependencies would be loaded at every start of the program. */
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "kernel/parallel.hpp"
#include "image_impl.hpp"

namespace fc_img
{

void file_bytes::reserve(size_t n, const std::string &path)
{
    if (n <= cap_)
        return;
    void *p = big_alloc(n); /* on huge pages when large */
    if (!p)
        throw failure{FC_ENOMEM, path + ": out of memory reading the file"};
    if (len_)
        std::memcpy(p, buf_, len_);
    big_free(buf_, cap_);
    buf_ = static_cast<unsigned char *>(p);
    cap_ = n;
}

file_bytes::file_bytes(const std::string &path)
{
    int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw failure{FC_EIO, path + ": cannot open: " + std::strerror(errno)};
    struct stat st;
    if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        close(fd);
        throw failure{FC_EIO, path + ": cannot open: " + std::strerror(EISDIR)};
    }
    try {
        /* one buffer of the file's size (one byte more, to see the end), else growing */
        reserve(S_ISREG(st.st_mode) && st.st_size > 0 ? (size_t)st.st_size + 1 : (size_t)1 << 16,
                path);
        for (;;) {
            if (len_ == cap_)
                reserve(2 * cap_, path);
            ssize_t got = read(fd, buf_ + len_, cap_ - len_);
            if (got < 0 && errno == EINTR)
                continue;
            if (got < 0)
                throw failure{FC_EIO, path + ": read error: " + std::strerror(errno)};
            if (got == 0)
                break;
            len_ += (size_t)got;
        }
    } catch (...) {
        close(fd);
        big_free(buf_, cap_);
        throw;
    }
    close(fd);
}

file_bytes::~file_bytes()
{
    big_free(buf_, cap_);
}

namespace
{

enum class kind { png, jpeg, tiff, unknown };

kind sniff(bytes b)
{
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() >= 8 && std::memcmp(b.data(), png, 8) == 0)
        return kind::png;
    if (b.size() >= 2 && b[0] == 0xff && b[1] == 0xd8) /* SOI; the rest is checked later */
        return kind::jpeg;
    if (b.size() >= 4 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                          (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42)))
        return kind::tiff;
    return kind::unknown;
}

std::string describe_unknown(bytes b)
{
    if (b.size() >= 6 && std::memcmp(b.data(), "GIF8", 4) == 0)
        return "GIF";
    if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M')
        return "BMP";
    if (b.size() >= 12 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
        return "WebP";
    return "unknown";
}

/* A PNG's width and height from its IHDR chunk, its chunks' CRCs checked, IEND at the end. */
void png_dimensions(bytes b, const std::string &name, unsigned long long &w, unsigned long long &h)
{
    const size_t n = b.size();
    if (n < 33 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
        throw failure{FC_EFORMAT, name + ": malformed PNG: no IHDR header"};
    w = be32(&b[16]);
    h = be32(&b[20]);
    if (w == 0 || h == 0)
        throw failure{FC_EFORMAT, name + ": malformed PNG: width or height 0"};
    /* the last chunk must be IEND, else the file was cut short */
    if (n < 45 || std::memcmp(b.data() + n - 8, "IEND", 4) != 0)
        throw failure{FC_EFORMAT, name + ": truncated PNG (no IEND chunk at the end)"};
    /* every chunk's CRC, so that a damaged file is reported here in one line rather
     * than by libpng on standard error ("libpng error: IHDR: CRC error") */
    for (size_t i = 8; i + 12 <= n;) {
        unsigned long len = be32(&b[i]);
        if (len > n - i - 12)
            throw failure{FC_EFORMAT, name + ": malformed PNG: a chunk runs past the end"};
        unsigned long crc =
            crc32(crc32(0L, Z_NULL, 0), &b[i + 4], (uInt)(len + 4)); /* type and data */
        if (crc != be32(&b[i + 8 + len]))
            throw failure{FC_EFORMAT, name + ": corrupt PNG: CRC error in chunk " +
                                          std::string((const char *)&b[i + 4], 4)};
        i += 12 + len;
    }
}

/* A JPEG's width and height from its frame header; its end-of-image marker there. */
void jpeg_dimensions(bytes b, const std::string &name, unsigned long long &w, unsigned long long &h)
{
    const size_t n = b.size();
    size_t i = 2;
    w = h = 0;
    while (i + 4 <= n) {
        if (b[i] != 0xff) {
            i++;
            continue;
        }
        unsigned m = b[i + 1];
        if (m == 0xff) {
            i++;
            continue;
        }
        if (m == 0xd8 || m == 0x01 || (m >= 0xd0 && m <= 0xd7)) {
            i += 2;
            continue;
        }
        unsigned len = be16(&b[i + 2]);
        bool sof = (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc);
        if (sof) {
            if (i + 9 > n)
                break;
            h = be16(&b[i + 5]);
            w = be16(&b[i + 7]);
            break;
        }
        i += 2 + len;
    }
    if (w == 0 || h == 0)
        throw failure{FC_EFORMAT, name + ": malformed or truncated JPEG: no frame header"};
    /* a complete JPEG ends with the EOI marker (allow trailing padding) */
    size_t tail = n > 64 ? n - 64 : 0;
    bool eoi = false;
    for (size_t j = n - 1; j > tail; j--)
        if (b[j - 1] == 0xff && b[j] == 0xd9) {
            eoi = true;
            break;
        }
    if (!eoi)
        throw failure{FC_EFORMAT, name + ": truncated JPEG (no end-of-image marker)"};
}

/* A TIFF's width and height from its first IFD; its strips or tiles within the file. */
void tiff_dimensions(bytes b, const std::string &name, unsigned long long &w, unsigned long long &h)
{
    const size_t n = b.size();
    /* tags 256 (width) and 257 (height) */
    bool le = b[0] == 'I';
    auto u16 = [&](size_t o) -> unsigned long {
        if (o + 2 > n)
            throw failure{FC_EFORMAT, name + ": truncated TIFF header"};
        return le ? (unsigned long)b[o] | (unsigned long)b[o + 1] << 8 : be16(&b[o]);
    };
    auto u32 = [&](size_t o) -> unsigned long {
        if (o + 4 > n)
            throw failure{FC_EFORMAT, name + ": truncated TIFF header"};
        return le ? (unsigned long)b[o] | (unsigned long)b[o + 1] << 8 |
                        (unsigned long)b[o + 2] << 16 | (unsigned long)b[o + 3] << 24
                  : be32(&b[o]);
    };
    size_t ifd = u32(4);
    unsigned long cnt = u16(ifd);
    w = h = 0;
    /* strip or tile offsets (273, 324) and byte counts (279, 325): each array is count
     * values of type SHORT (3) or LONG (4), inline when they fit in 4 bytes */
    struct arr {
        unsigned long type = 0, count = 0, at = 0;
    } off, len;
    for (unsigned long t = 0; t < cnt; t++) {
        size_t e = ifd + 2 + 12 * t;
        unsigned long tag = u16(e), type = u16(e + 2), count = u32(e + 4);
        unsigned long v = type == 3 ? u16(e + 8) : u32(e + 8);
        if (tag == 256)
            w = v;
        else if (tag == 257)
            h = v;
        else if (tag == 273 || tag == 324 || tag == 279 || tag == 325) {
            arr &a = (tag == 273 || tag == 324) ? off : len;
            a.type = type;
            a.count = count;
            a.at = (count * (type == 3 ? 2 : 4) <= 4) ? e + 8 : u32(e + 8);
        }
    }
    if (w == 0 || h == 0)
        throw failure{FC_EFORMAT, name + ": malformed TIFF: no image width or height"};
    if (off.count && off.count == len.count) {
        auto get = [&](const arr &a, unsigned long i) {
            return a.type == 3 ? u16(a.at + 2 * i) : u32(a.at + 4 * i);
        };
        for (unsigned long i = 0; i < off.count; i++)
            if ((unsigned long long)get(off, i) + get(len, i) > n)
                throw failure{FC_EFORMAT, name + ": truncated TIFF (image data beyond the end "
                                                 "of the file)"};
    }
}

/* Width and height from the header; throws on a truncated or malformed header. */
void dimensions(kind k, bytes b, const std::string &name, unsigned long long &w,
                unsigned long long &h)
{
    if (k == kind::png)
        png_dimensions(b, name, w, h);
    else if (k == kind::jpeg)
        jpeg_dimensions(b, name, w, h);
    else
        tiff_dimensions(b, name, w, h);
}

} // namespace

cv::Mat decode(bytes buf, const std::string &name, unsigned long long max_pixels, int threads,
               chroma_sampling *chroma)
{
    if (chroma)
        *chroma = chroma_sampling{};
    if (buf.empty())
        throw failure{FC_EFORMAT, name + ": empty file (0 bytes)"};
    kind k = sniff(buf);
    if (k == kind::unknown)
        throw failure{FC_EUNSUPPORTED, name + ": unsupported image format (" +
                                           describe_unknown(buf) +
                                           "): give a PNG, JPEG or TIFF file"};
    unsigned long long w = 0, h = 0;
    dimensions(k, buf, name, w, h);
    if (w == 0 || h == 0 || w > (1ull << 31) || h > (1ull << 31) || w * h > max_pixels)
        throw failure{FC_ELIMIT, name + ": image of " + std::to_string(w) + " x " +
                                     std::to_string(h) + " pixels exceeds the limit of " +
                                     std::to_string(max_pixels) + " pixels"};
    cv::Mat m;
    if (k == kind::jpeg) {
        if (w * h >= (1ull << 20)) {
            const int t = threads > 0 ? threads : thread_budget::current();
            m = decode_jpeg_parallel(buf, t);
            if (m.empty())
                m = decode_jpeg_split(buf.data(), buf.size(), t);
        }
        if (m.empty())
            m = decode_jpeg(buf.data(), buf.size(), name); /* throws on damaged data */
        if (chroma && m.channels() == 3)
            *chroma = jpeg_chroma_sampling(buf.data(), buf.size());
    } else if (k == kind::png) {
        m = decode_png(buf.data(), buf.size(), name);
    } else {
        m = decode_tiff(buf.data(), buf.size(), name);
    }
    if (m.empty())
        throw failure{FC_EFORMAT, name + ": cannot decode the image (corrupt or truncated)"};
    /* a TIFF with orientation 5 to 8 (transposed) is turned upright, as OpenCV does */
    bool transposed =
        k == kind::tiff && (unsigned long long)m.cols == h && (unsigned long long)m.rows == w;
    if (((unsigned long long)m.cols != w || (unsigned long long)m.rows != h) && !transposed)
        throw failure{FC_EFORMAT, name + ": decoded size differs from the header (corrupt file)"};
    int d = m.depth();
    if (d != CV_8U && d != CV_16U)
        throw failure{FC_EUNSUPPORTED, name + ": only 8- and 16-bit integer images are supported"};
    if (m.channels() != 1 && m.channels() != 3 && m.channels() != 4)
        throw failure{FC_EUNSUPPORTED, name + ": " + std::to_string(m.channels()) +
                                           " channels: only grey, colour and colour+alpha"};
    return m;
}

} // namespace fc_img
