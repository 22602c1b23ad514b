#pragma once
/// The driver's random numbers: xoshiro256** seeded through splitmix64, and normal deviates by Box–Muller.
/// Written here rather than taken from <random> because a recorded drive must be reproducible from its seed on any
/// build: the engines of <random> are specified exactly, but std::normal_distribution's algorithm is not (libstdc++
/// and libc++ draw different sequences from the same engine), so the same seed would give another drive.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace adas::driver {

/// A small, fast, seeded pseudo-random generator with a fully specified sequence (xoshiro256**, Blackman & Vigna).
class prng {
public:
    /// Seeds the four state words from `seed` with splitmix64 (any seed, 0 included, gives a valid state).
    explicit prng(std::uint64_t seed = 0) { reseed(seed); }

    /// Restarts the sequence from `seed`.
    void reseed(std::uint64_t seed)
    {
        for (auto& w : s_) {
            seed += 0x9e3779b97f4a7c15ULL;
            std::uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            w = z ^ (z >> 31);
        }
        has_spare_ = false;
    }

    /// The next 64 random bits.
    std::uint64_t next()
    {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    /// Uniform in [0, 1), from the top 53 bits (every value a multiple of 2^-53).
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    /// Standard normal deviate (mean 0, standard deviation 1) by the Box–Muller transform; the second deviate of
    /// each pair is kept for the next call.
    double normal()
    {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        const double u1 = 1.0 - uniform(); // (0, 1]: log never sees 0
        const double u2 = uniform();
        const double r = std::sqrt(-2.0 * std::log(u1));
        const double a = 2.0 * std::numbers::pi * u2;
        spare_ = r * std::sin(a);
        has_spare_ = true;
        return r * std::cos(a);
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4]{};
    double spare_ = 0.0;
    bool has_spare_ = false;
};

} // namespace adas::driver
