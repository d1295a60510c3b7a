/* feedcov_bench_jpeg_skip: what skipping rows costs against decoding them, with libjpeg
 * (best of N of each, the file in memory): the fraction F that the split decoder of JPEGs
 * without restart markers (src/image/codec/jpeg_decode.cpp) sizes its parts by. Not a test.
 * Usage: feedcov_bench_jpeg_skip FILE.jpg [RUNS]. GPL-3.0-or-later. */
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <jpeglib.h>

/* one pass over the file: every row decoded (skip false) or every row but the last
 * skipped with jpeg_skip_scanlines and the last decoded; returns the seconds */
static double pass(const std::vector<unsigned char> &b, bool skip)
{
    jpeg_decompress_struct d;
    jpeg_error_mgr e;
    d.err = jpeg_std_error(&e); /* a damaged file ends the program, as libjpeg does */
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, b.data(), (unsigned long)b.size());
    jpeg_read_header(&d, TRUE);
    if (d.num_components == 3)
        d.out_color_space = JCS_EXT_BGR;
    jpeg_start_decompress(&d);
    std::vector<unsigned char> row((size_t)d.output_width * (size_t)d.output_components);
    JSAMPROW r = row.data();
    const auto t0 = std::chrono::steady_clock::now();
    if (skip)
        jpeg_skip_scanlines(&d, d.output_height - 1);
    while (d.output_scanline < d.output_height)
        jpeg_read_scanlines(&d, &r, 1);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    jpeg_finish_decompress(&d);
    jpeg_destroy_decompress(&d);
    return s;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: feedcov_bench_jpeg_skip FILE.jpg [RUNS]\n");
        return 2;
    }
    const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
    FILE *f = std::fopen(argv[1], "rb");
    if (!f) {
        std::fprintf(stderr, "feedcov_bench_jpeg_skip: cannot open %s\n", argv[1]);
        return 1;
    }
    std::vector<unsigned char> b;
    unsigned char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
        b.insert(b.end(), buf, buf + n);
    std::fclose(f);
    double dec = 1e300, skp = 1e300;
    for (int i = 0; i < runs; i++) {
        const double a = pass(b, false), c = pass(b, true);
        dec = a < dec ? a : dec;
        skp = c < skp ? c : skp;
    }
    std::printf("decode %.4f s, skip %.4f s, skip / decode %.3f (best of %d)\n", dec, skp,
                skp / dec, runs);
    return 0;
}
