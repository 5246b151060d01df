#include "sampler.hpp"

#include "util/log.hpp"

namespace gilab {

uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
    uint32_t w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    do {
        i ^= p;
        i *= 0xe170893d;
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i *= 0x0929eb3f;
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i *= 1 | p >> 27;
        i *= 0x6935fa69;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3;
        i ^= (i & w) >> 2;
        i *= 0xc860a3df;
        i &= w;
        i ^= i >> 5;
    } while (i >= l);
    return (i + p) % l;
}

Sampler::Sampler(const SamplerDesc& d)
    : spp_(uint32_t(std::max(1, d.sample_count))), seed_(d.seed) {
    kind_ = d.pattern == SamplerDesc::Pattern::Independent ? Kind::Independent : Kind::Stratified;
    // ldsampler, halton, sobol: low-discrepancy sequences; stratified is the closest we have.
    if (d.pattern == SamplerDesc::Pattern::StratifiedStandIn)
        warn("sampler '" + d.type + "' is rendered with the stratified sampler");
}

// words: [0] stream key of (seed, pixel, sample), [1] sample index, [2] dimension,
// [3] key of (seed, pixel) alone, shared by a pixel's samples for stratification.
void Sampler::start(gl_sampler& s, uint32_t px, uint32_t py, uint32_t index) const {
    start_words(seed_, s, px, py, index);
}

float Sampler::next_1d(gl_sampler& s) const {
    uint64_t dim = s.words[2]++;
    uint64_t h = draw_hash(s, dim);
    if (kind_ == Kind::Stratified && s.words[1] < spp_) {
        // Each dimension is a jittered stratification of the pixel's spp samples.
        uint32_t key = uint32_t(mix64(s.words[3] ^ (dim + 0x51ed27ull)));
        uint32_t stratum = permute(uint32_t(s.words[1]), spp_, key);
        float u = (float(stratum) + high_unit(h)) / float(spp_);
        return std::min(u, 0x1.fffffep-1f);
    }
    return high_unit(h);
}

void Sampler::next_2d(gl_sampler& s, float& u1, float& u2) const {
    if (kind_ == Kind::Independent) { // one mix, two disjoint 24-bit fields of it
        uint64_t dim = s.words[2];
        s.words[2] += 2;
        uint64_t h = draw_hash(s, dim);
        u1 = high_unit(h);
        u2 = low_unit(h);
        return;
    }
    u1 = next_1d(s);
    u2 = next_1d(s);
}

} // namespace gilab
