#include "image_compare.h"

#include <cstdio>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace inkgrid::test {

namespace OIIO = OIIO_NAMESPACE;

Comparison compare_images(const Image& a, const Image& b, double fail_threshold) {
    const OIIO::ImageSpec spec_a(a.width, a.height, a.channels, OIIO::TypeDesc::FLOAT);
    const OIIO::ImageSpec spec_b(b.width, b.height, b.channels, OIIO::TypeDesc::FLOAT);
    const OIIO::ImageBuf buf_a(spec_a, const_cast<float*>(a.pixels.data()));
    const OIIO::ImageBuf buf_b(spec_b, const_cast<float*>(b.pixels.data()));
    const auto result = OIIO::ImageBufAlgo::compare(buf_a, buf_b, float(fail_threshold), 1.0f);
    return {result.rms_error, result.maxerror, static_cast<long long>(result.nfail),
            static_cast<long long>(a.width) * a.height};
}

std::string describe(const Comparison& c) {
    char text[160];
    std::snprintf(text, sizeof text, "rmse %.5f, max %.4f, %lld of %lld pixels above threshold",
                  c.rmse, c.max_error, c.fail_count, c.pixels);
    return text;
}

} // namespace inkgrid::test
