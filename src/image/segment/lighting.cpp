/* feedcov image front end: the background surface for uneven lighting. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "kernel/parallel.hpp"
#include "kernel/stats.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* Tiles without enough background take the mean of their valid neighbours, pass after
 * pass, until every tile has a value. */
void fill_tiles(std::vector<float> &grid, std::vector<char> &valid, int nvalid, int gw, int gh,
                int ch)
{
    for (int pass = 0; pass < gw + gh && nvalid < gw * gh; pass++) {
        std::vector<char> nv = valid;
        for (int gy = 0; gy < gh; gy++)
            for (int gx = 0; gx < gw; gx++) {
                size_t g = (size_t)gy * gw + gx;
                if (valid[g])
                    continue;
                double acc[3] = {0, 0, 0};
                int n = 0;
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int ax = gx + dx, ay = gy + dy;
                        if (ax < 0 || ay < 0 || ax >= gw || ay >= gh)
                            continue;
                        size_t a = (size_t)ay * gw + ax;
                        if (!valid[a])
                            continue;
                        for (int k = 0; k < ch; k++)
                            acc[k] += grid[a * ch + k];
                        n++;
                    }
                if (n) {
                    for (int k = 0; k < ch; k++)
                        grid[g * ch + k] = (float)(acc[k] / n);
                    nv[g] = 1;
                    nvalid++;
                }
            }
        valid.swap(nv);
    }
}

/* The 3x3 median of the grid, per channel, against outlier tiles. */
std::vector<float> median3(const std::vector<float> &grid, int gw, int gh, int ch)
{
    std::vector<float> sm = grid;
    for (int gy = 0; gy < gh; gy++)
        for (int gx = 0; gx < gw; gx++)
            for (int k = 0; k < ch; k++) {
                std::vector<float> nb;
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int ax = gx + dx, ay = gy + dy;
                        if (ax >= 0 && ay >= 0 && ax < gw && ay < gh)
                            nb.push_back(grid[((size_t)ay * gw + ax) * ch + k]);
                    }
                sm[((size_t)gy * gw + gx) * ch + k] = (float)median_of(nb);
            }
    return sm;
}

} // namespace

/* Tile medians of the samples classed as background (distance <= t from bg). */
bool tile_surface(const big_vector<sample> &smp, const big_vector<float> &d, double t, int W, int H,
                  background &bg)
{
    int tile = std::max(32, (int)std::lround(std::max(W, H) / 24.0));
    int gw = (W + tile - 1) / tile, gh = (H + tile - 1) / tile;
    int ch = bg.ch;
    /* the background samples' values by tile and channel, in one array: tile g's
     * channel k are vals[(at[g] * ch + k * nbg[g]) ...][nbg[g]] */
    const size_t ng = (size_t)gw * gh;
    std::vector<int> all(ng, 0);
    std::vector<size_t> nbg(ng, 0), at(ng + 1, 0);
    for (size_t i = 0; i < smp.size(); i++) {
        size_t g = (size_t)(smp[i].y / tile) * gw + smp[i].x / tile;
        all[g]++;
        if (d[i] <= t)
            nbg[g]++;
    }
    for (size_t g = 0; g < ng; g++)
        at[g + 1] = at[g] + nbg[g];
    big_vector<float> vals(at[ng] * ch);
    std::vector<size_t> fill(ng, 0);
    for (size_t i = 0; i < smp.size(); i++) {
        if (!(d[i] <= t))
            continue;
        size_t g = (size_t)(smp[i].y / tile) * gw + smp[i].x / tile;
        for (int k = 0; k < ch; k++)
            vals[at[g] * ch + k * nbg[g] + fill[g]] = smp[i].v[k];
        fill[g]++;
    }
    std::vector<float> grid(ng * ch, 0.f);
    std::vector<char> valid(ng, 0);
    /* the tiles' medians in parallel (each tile its own slice of vals) */
    parallel_ranges(cv::Range(0, (int)ng), [&](const cv::Range &r) {
        for (int gi = r.start; gi < r.end; gi++) {
            const size_t g = (size_t)gi, n = nbg[g];
            if (n >= 8 && n >= (size_t)(0.3 * all[g])) {
                for (int k = 0; k < ch; k++) {
                    float *b = vals.data() + at[g] * ch + k * n;
                    grid[g * ch + k] = (float)median_of(b, b + n);
                }
                valid[g] = 1;
            }
        }
    });
    int nvalid = 0;
    for (size_t g = 0; g < ng; g++)
        nvalid += valid[g];
    if (nvalid == 0)
        return false;
    fill_tiles(grid, valid, nvalid, gw, gh, ch);
    std::vector<float> sm = median3(grid, gw, gh, ch);
    bg.tile = tile;
    bg.gw = gw;
    bg.gh = gh;
    bg.grid.swap(sm);
    return true;
}

} // namespace fc_img
