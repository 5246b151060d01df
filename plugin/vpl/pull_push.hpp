// Pull-push hole filling for imperfect shadow maps, as the seed (section 3.3.1) states it, on a
// square depth map of side 2^n where a texel is a depth or kUndefined:
//   pull: from the finest level to coarser ones, each texel of level k+1 is the mean of the
//         defined texels of its 2x2 block in level k; a block with none stays undefined. The
//         pull stops at the first level with every texel defined.
//   push: from the coarsest level made back to the finest, every undefined texel takes the
//         value at its place in the next coarser level.
// Defined texels are never changed. A map with no defined texel stays all undefined.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gilab {

using std::size_t;

constexpr float kUndefined = -1.f;

struct PullPushResult {
    int levels = 1; // levels in the pyramid, the input included (1: it was complete)
    bool filled = true;
};

// `map` has side*side texels, side a power of two (1 included).
inline PullPushResult pull_push(std::vector<float>& map, int side) {
    std::vector<std::vector<float>> pyramid;
    std::vector<int> sides;
    auto complete = [](const std::vector<float>& m) {
        for (float v : m)
            if (v == kUndefined) return false;
        return true;
    };
    PullPushResult r;
    if (complete(map)) return r;
    // pull
    const std::vector<float>* fine = &map;
    int s = side;
    while (s > 1) {
        int c = s / 2;
        std::vector<float> coarse(size_t(c) * size_t(c), kUndefined);
        for (int y = 0; y < c; ++y)
            for (int x = 0; x < c; ++x) {
                float sum = 0.f;
                int n = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        float v = (*fine)[size_t(2 * y + dy) * size_t(s) + size_t(2 * x + dx)];
                        if (v != kUndefined) {
                            sum += v;
                            ++n;
                        }
                    }
                if (n) coarse[size_t(y) * size_t(c) + size_t(x)] = sum / float(n);
            }
        pyramid.push_back(std::move(coarse));
        sides.push_back(c);
        fine = &pyramid.back();
        s = c;
        if (complete(pyramid.back())) break;
    }
    r.levels = int(pyramid.size()) + 1;
    if (pyramid.empty() ||
        !complete(pyramid.back())) { // 1x1 and still undefined: there was nothing to spread
        r.filled = false;
        return r;
    }
    // push
    for (int k = int(pyramid.size()) - 1; k >= 0; --k) {
        std::vector<float>& target = k == 0 ? map : pyramid[size_t(k) - 1];
        int ts = k == 0 ? side : sides[size_t(k) - 1];
        const std::vector<float>& from = pyramid[size_t(k)];
        int fs = sides[size_t(k)];
        for (int y = 0; y < ts; ++y)
            for (int x = 0; x < ts; ++x) {
                float& v = target[size_t(y) * size_t(ts) + size_t(x)];
                if (v == kUndefined) v = from[size_t(y / 2) * size_t(fs) + size_t(x / 2)];
            }
    }
    return r;
}

} // namespace gilab
