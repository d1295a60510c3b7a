/* feedcov image front end: decoding a JPEG with restart markers on several cores.
 * GPL-3.0-or-later.
 *
 * A baseline JPEG's entropy-coded data is one serial stream, but a restart marker (RSTn,
 * present when the file has a DRI segment, as most camera and phone JPEGs do) resets the
 * DC predictions: the data between two markers decodes on its own. When every restart
 * interval is a whole number of MCU rows, the image is cut into horizontal bands of
 * intervals; each band becomes a JPEG of its own (the original header segments, the
 * frame header with the band's height, its intervals with the markers renumbered from
 * RST0, EOI), decoded by libjpeg (decode_jpeg) on its own core. A band is decoded with one interval
 * of its neighbours on either side, whose rows are then dropped: chroma upsampling looks at the
 * neighbouring rows, and this way every kept row sees exactly what it sees in a decode of the whole
 * file, so the result is bit-identical to cv::imdecode (tested). Anything else (progressive or
 * arithmetic coding, several scans, intervals that are not whole MCU rows, a marker out of
 * sequence) gives an empty Mat: the caller decodes serially. */
#include <algorithm>
#include <atomic>
#include <cstring>

#include "kernel/parallel.hpp"
#include "image_impl.hpp"

namespace fc_img
{

namespace
{

struct layout {
    size_t sof = 0, sof_len = 0; /* offset of the SOF marker, segment length */
    size_t data = 0;             /* first byte of entropy-coded data */
    unsigned width = 0, height = 0, mcu_h = 0, mcus_per_row = 0, restart = 0, ncomp = 0;
    std::vector<std::pair<size_t, size_t>> intervals; /* [begin, end) of each interval */
};

/* Parses the header and finds the restart intervals; false if the file is not one
 * this decoder handles. */
bool parse(bytes b, layout &L)
{
    const size_t n = b.size();
    size_t i = 2;
    unsigned ncomp = 0, hmax = 1, vmax = 1;
    bool have_sof = false;
    while (i + 4 <= n) {
        if (b[i] != 0xff)
            return false;
        unsigned m = b[i + 1];
        if (m == 0xff) {
            i++;
            continue;
        }
        unsigned len = be16(&b[i + 2]);
        if (len < 2 || i + 2 + len > n)
            return false;
        const unsigned char *s = &b[i + 4];
        if (m == 0xc0 || m == 0xc1) { /* baseline or extended sequential, Huffman */
            if (have_sof || len < 8 || s[0] != 8)
                return false;
            L.height = be16(s + 1);
            L.width = be16(s + 3);
            ncomp = s[5];
            if (ncomp == 0 || len != 8 + 3 * ncomp)
                return false;
            for (unsigned c = 0; c < ncomp; c++) {
                hmax = std::max(hmax, (unsigned)(s[6 + 3 * c + 1] >> 4));
                vmax = std::max(vmax, (unsigned)(s[6 + 3 * c + 1] & 15));
            }
            L.sof = i;
            L.sof_len = len;
            have_sof = true;
        } else if ((m >= 0xc2 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc)) {
            return false; /* progressive, lossless, hierarchical or arithmetic */
        } else if (m == 0xdd) {
            if (len != 4)
                return false;
            L.restart = be16(s);
        } else if (m == 0xda) {
            if (!have_sof || s[0] != ncomp) /* one scan with every component */
                return false;
            L.data = i + 2 + len;
            break;
        }
        i += 2 + len;
    }
    if (!have_sof || !L.data || !L.restart || !L.width || !L.height)
        return false;
    /* a single-component scan is not interleaved: its MCU is one 8 x 8 block */
    if (ncomp != 1 && ncomp != 3) /* CMYK and others: left to OpenCV */
        return false;
    L.ncomp = ncomp;
    unsigned mw = ncomp == 1 ? 8 : 8 * hmax, mh = ncomp == 1 ? 8 : 8 * vmax;
    L.mcu_h = mh;
    L.mcus_per_row = (L.width + mw - 1) / mw;
    unsigned mcu_rows = (L.height + mh - 1) / mh;
    if (L.restart % L.mcus_per_row)
        return false;
    size_t total = (size_t)L.mcus_per_row * mcu_rows;
    size_t expect = (total + L.restart - 1) / L.restart;
    /* the intervals: split the data at RST markers, in sequence, up to EOI */
    size_t start = L.data;
    unsigned next = 0;
    for (size_t j = L.data; j + 1 < n; j++) {
        if (b[j] != 0xff)
            continue;
        unsigned m = b[j + 1];
        if (m == 0x00 || m == 0xff)
            continue; /* stuffed byte or fill */
        if (m >= 0xd0 && m <= 0xd7) {
            if (m != 0xd0 + next)
                return false;
            next = (next + 1) & 7;
            L.intervals.push_back({start, j});
            start = j + 2;
            j++;
            continue;
        }
        if (m != 0xd9) /* another scan or segment after the data */
            return false;
        L.intervals.push_back({start, j});
        break;
    }
    return L.intervals.size() == expect && expect >= 2;
}

} // namespace

cv::Mat decode_jpeg_parallel(bytes b, int threads)
{
    layout L;
    if (threads < 2 || !parse(b, L))
        return cv::Mat();
    const size_t N = L.intervals.size();
    const unsigned rows_per = L.restart / L.mcus_per_row * L.mcu_h; /* pixel rows */
    const int bands = (int)std::min<size_t>((size_t)threads, N / 2);
    if (bands < 2)
        return cv::Mat();
    /* each band copies the rows it keeps into place itself (disjoint rows) */
    cv::Mat out((int)L.height, (int)L.width, L.ncomp == 3 ? CV_8UC3 : CV_8UC1);
    std::atomic<bool> ok{true};
    parallel_ranges(cv::Range(0, bands), [&](const cv::Range &r) {
        for (int k = r.start; k < r.end && ok; k++) {
            size_t a = N * (size_t)k / (size_t)bands, e = N * (size_t)(k + 1) / (size_t)bands;
            size_t a2 = a ? a - 1 : 0, e2 = std::min(e + 1, N); /* with one neighbour each */
            unsigned top = (unsigned)a2 * rows_per;
            unsigned bottom = std::min<unsigned>((unsigned)e2 * rows_per, L.height);
            big_vector<unsigned char> s; /* 1 MB and more: on huge pages */
            s.reserve(L.intervals[e2 - 1].second - L.intervals[a2].first + L.data + 16);
            s.insert(s.end(), b.data(), b.data() + (long)L.sof);
            size_t sof_end = L.sof + 2 + L.sof_len;
            s.insert(s.end(), b.data() + (long)L.sof, b.data() + (long)sof_end);
            unsigned hh = bottom - top;
            s[L.sof + 5] = (unsigned char)(hh >> 8);
            s[L.sof + 6] = (unsigned char)(hh & 255);
            s.insert(s.end(), b.data() + (long)sof_end, b.data() + (long)L.data);
            for (size_t q = a2; q < e2; q++) {
                if (q > a2) {
                    s.push_back(0xff);
                    s.push_back((unsigned char)(0xd0 + ((q - a2 - 1) & 7)));
                }
                s.insert(s.end(), b.data() + (long)L.intervals[q].first,
                         b.data() + (long)L.intervals[q].second);
            }
            s.push_back(0xff);
            s.push_back(0xd9);
            unsigned from = (unsigned)a * rows_per,
                     to = std::min<unsigned>((unsigned)e * rows_per, L.height);
            /* its own rows straight into the image; the neighbours' only for context */
            if (!decode_jpeg_band(s.data(), s.size(), out, from - top, to - from, from))
                ok = false;
        }
    });
    if (!ok)
        return cv::Mat();
    return out;
}

} // namespace fc_img
