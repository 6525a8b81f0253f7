// Image comparison through OpenImageIO, for tests with reference images.
#pragma once

#include "renderer/image.h"

#include <string>

namespace inkgrid::test {

struct Comparison {
    double rmse = 0;          ///< over all pixels and channels
    double max_error = 0;     ///< largest absolute channel difference
    long long fail_count = 0; ///< pixels above the fail threshold
    long long pixels = 0;
};

/// OIIO::ImageBufAlgo::compare of two same-sized images, with the OIIO testsuite's per-pixel
/// fail threshold (0.004 by default).
Comparison compare_images(const Image& a, const Image& b, double fail_threshold = 0.004);

/// "rmse 0.0123, max 0.4, 12 of 6144 pixels above 0.004": for test messages.
std::string describe(const Comparison& c);

} // namespace inkgrid::test
