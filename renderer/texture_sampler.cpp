#include "renderer/texture_sampler.h"

#include "renderer/image_rows.h"
#include "renderer/mip_pyramid.h"
#include "renderer/parallel_each.h"
#include "renderer/srgb_curve.h"
#include "renderer/texture_error.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

/// Integer files hold sRGB unless they say otherwise; float files hold linear values.
bool is_srgb(const OIIO::ImageSpec& spec) {
    const std::string space = spec.get_string_attribute("oiio:ColorSpace");
    // Files tagged with a plain 2.2 gamma are close enough to sRGB to decode as such.
    if (!space.empty())
        return space == "sRGB" || space == "srgb_rec709_scene" || space == "Gamma2.2" ||
               space == "GammaCorrected2.2";
    return !spec.format.is_floating_point();
}

/// The linear value of each 8-bit code: OpenImageIO's conversion of the code to a float, then
/// srgb_to_linear() of it when the file holds sRGB.
std::array<float, 256> code_values(bool srgb) {
    std::array<std::uint8_t, 256> codes;
    for (int c = 0; c < 256; ++c) codes[std::size_t(c)] = std::uint8_t(c);
    std::array<float, 256> values;
    OIIO::convert_types(OIIO::TypeDesc::UINT8, codes.data(), OIIO::TypeDesc::FLOAT, values.data(),
                        256);
    if (srgb)
        for (float& v : values) v = srgb_to_linear(v);
    return values;
}

/// Texel i of `pixels` (`channels` a pixel) as RGB, each channel through `value`; grey files fill
/// all three.
template <class T, class Value>
glm::vec3 texel_rgb(const T* pixels, int channels, std::size_t i, Value&& value) {
    const T* t = pixels + i * std::size_t(channels);
    return {value(t[0]), value(t[channels > 1 ? 1 : 0]), value(t[channels > 2 ? 2 : 0])};
}

/// An image file's rows as linear RGB, read top to bottom a band at a time (grey files fill all
/// three channels), so that the whole file is never held decoded.
class LinearRows {
  public:
    explicit LinearRows(const Texture& texture)
        : texture_(texture), input_(ImageRows::open(texture)) {
        const OIIO::ImageSpec& spec = input_->spec();
        srgb_ = is_srgb(spec);
        // The usual texture, 8 bits a channel, is read as its bytes, each decoded once per code
        // rather than per texel.
        const OIIO::TypeDesc type = ImageRows::texture_type(spec);
        bytes_ = type == OIIO::TypeDesc::UINT8;
        if (bytes_) code_values_ = code_values(srgb_);
        rows_.emplace(*input_, type);
    }

    int width() const { return input_->spec().width; }
    int height() const { return input_->spec().height; }

    /// Row y (0 at the top) into `row`; rows in order. Throws TextureFileError.
    void read(int y, glm::vec3* row) {
        const void* pixels = rows_->row(y);
        if (!pixels) throw TextureFileError(texture_, rows_->problem());
        const int channels = input_->spec().nchannels;
        const std::size_t count = std::size_t(width());
        if (bytes_) {
            const auto* codes = static_cast<const std::uint8_t*>(pixels);
            for (std::size_t i = 0; i < count; ++i)
                row[i] = texel_rgb(codes, channels, i,
                                   [&](std::uint8_t code) { return code_values_[code]; });
            return;
        }
        // Decoded before any filtering, so that every filter averages light, not sRGB codes.
        const auto* values = static_cast<const float*>(pixels);
        for (std::size_t i = 0; i < count; ++i)
            row[i] = texel_rgb(values, channels, i,
                               [&](float v) { return srgb_ ? srgb_to_linear(v) : v; });
    }

  private:
    const Texture& texture_;
    std::unique_ptr<OIIO::ImageInput> input_;
    bool srgb_ = false, bytes_ = false;
    std::array<float, 256> code_values_{};
    std::optional<ImageRows> rows_;
};

/// A summed-area table over one image, repeating periodically, in double precision so that
/// large tables keep small box averages accurate.
class SummedAreaTable {
  public:
    explicit SummedAreaTable(LinearRows& image) {
        width_ = image.width(), height_ = image.height();
        // sums_ has a zero row and column in front: sums_(x, y) is the sum over [0,x) x [0,y).
        sums_.assign(std::size_t(width_ + 1) * (height_ + 1), glm::dvec3(0.0));
        std::vector<glm::vec3> texels(static_cast<std::size_t>(width_));
        for (int y = 0; y < height_; ++y) {
            image.read(y, texels.data());
            glm::dvec3 row(0.0);
            for (int x = 0; x < width_; ++x) {
                row += glm::dvec3(texels[std::size_t(x)]);
                at(x + 1, y + 1) = at(x + 1, y) + row;
            }
        }
    }

    /// Mean over the texel-space box [x0, x1] x [y0, y1] (y down), wrapping.
    glm::vec3 box_mean(double x0, double y0, double x1, double y1) const {
        const glm::dvec3 sum =
            integral(x1, y1) - integral(x0, y1) - integral(x1, y0) + integral(x0, y0);
        return glm::vec3(sum / ((x1 - x0) * (y1 - y0)));
    }

    int width() const { return width_; }
    int height() const { return height_; }

  private:
    glm::dvec3& at(int x, int y) { return sums_[std::size_t(y) * (width_ + 1) + x]; }
    const glm::dvec3& at(int x, int y) const { return sums_[std::size_t(y) * (width_ + 1) + x]; }

    /// The table at a real position inside one period, bilinear between texel corners.
    glm::dvec3 inside(double x, double y) const {
        const int ix = std::min(int(x), width_ - 1), iy = std::min(int(y), height_ - 1);
        const double fx = x - ix, fy = y - iy;
        const glm::dvec3 top = at(ix, iy) * (1 - fx) + at(ix + 1, iy) * fx;
        const glm::dvec3 bottom = at(ix, iy + 1) * (1 - fx) + at(ix + 1, iy + 1) * fx;
        return top * (1 - fy) + bottom * fy;
    }

    /// Integral of the periodic image over [0, x) x [0, y), for any real x and y.
    glm::dvec3 integral(double x, double y) const {
        const double qx = std::floor(x / width_), qy = std::floor(y / height_);
        const double rx = x - qx * width_, ry = y - qy * height_;
        return qx * qy * at(width_, height_) + qx * inside(width_, ry) + qy * inside(rx, height_) +
               inside(rx, ry);
    }

    int width_ = 0, height_ = 0;
    std::vector<glm::dvec3> sums_;
};

} // namespace

std::string texture_name_for_slot(const std::string& path, int slot) {
    const std::size_t file = path.rfind('/') + 1; // 0 when the path has no directory
    std::string dots;
    for (int i = 0; i < slot; ++i) dots += "./";
    return path.substr(0, file) + dots + path.substr(file);
}

class TextureSampler::ThreadState {
  public:
    OIIO::TextureSystem* system = nullptr;
    OIIO::TextureSystem::Perthread* oiio = nullptr;
    int slot = 0;
    /// This worker's handle of each texture, found on its first lookup (nullptr until then).
    std::vector<OIIO::TextureSystem::TextureHandle*> handles;
    ~ThreadState() {
        if (system && oiio) system->destroy_thread_info(oiio);
    }
};

struct TextureSampler::Impl {
    OIIO::TextureSystem* system = nullptr;
    struct Entry {
        TextureFilter filter;
        std::string path;
        OIIO::TextureSystem::TextureHandle* handle = nullptr;
        bool srgb = false;
        std::unique_ptr<SummedAreaTable> sat;
        std::unique_ptr<MipPyramid> pyramid;
    };
    std::vector<Entry> entries;

    /// The handle `state`'s worker slot looks texture `index` up through: its own record of the
    /// file, opened under the slot's name for it.
    /// Tricky: OpenImageIO 2.4 stores into a texture's file record at every lookup (its "recently
    /// used" flag), so workers on different cores that share a record pass its cache line back
    /// and forth at every lookup: a loop of lookups on 2 cores ran no faster than on one. Under
    /// different names the workers have records of their own, within the one cache and its
    /// memory limit. Should the file not open under the other name, the slot shares slot 0's.
    OIIO::TextureSystem::TextureHandle* handle_for(ThreadState& state, int index) const {
        const Entry& entry = entries[std::size_t(index)];
        if (state.slot == 0) return entry.handle;
        const OIIO::ustring name(texture_name_for_slot(entry.path, state.slot));
        OIIO::TextureSystem::TextureHandle* handle = system->get_texture_handle(name, state.oiio);
        if (!handle || !system->imagespec(handle, state.oiio)) { // opens the file once
            (void)system->geterror(); // the error is not the user's: slot 0's name opened
            return entry.handle;
        }
        return handle;
    }
};

TextureSampler::TextureSampler(const Scene& scene, int threads) : impl_(std::make_unique<Impl>()) {
    // A file is read by the reader its extension names, never by one that guesses (io/ sets the
    // same before checking the files; a scene built in code comes here directly).
    OIIO::attribute("try_all_readers", 0);
    for (const Texture& texture : scene.textures) {
        Impl::Entry entry{texture.filter, texture.path, nullptr, false, nullptr, nullptr};
        // The files kept in memory are read below; a cut-out's mask, which Cutouts reads, holds
        // no colour.
        if (texture.filter == TextureFilter::oiio) {
            if (!impl_->system) {
                impl_->system = OIIO::TextureSystem::create(false);
                impl_->system->attribute("automip", 1);     // MIP levels in memory for plain images
                impl_->system->attribute("gray_to_rgb", 1); // grey files fill all three channels
                // Colours as stored, as the other filters read them (ImageRows::open_config()).
                impl_->system->attribute("unassociatedalpha", 1);
                // Untiled images are cut into 64-pixel tiles: threads then seldom share one tile
                // (and its reference count), which kept the textured kitchen below 1.85x on 2
                // threads.
                impl_->system->attribute("autotile", 64);
                // Files with the same contents (maketx writes a hash into .tx files) would share
                // one record again, and with it the contention handle_for() avoids.
                impl_->system->attribute("deduplicate", 0);
            }
            const OIIO::ustring name(texture.path);
            entry.handle = impl_->system->get_texture_handle(name);
            OIIO::ImageSpec spec;
            if (!entry.handle || !impl_->system->get_imagespec(name, 0, spec))
                throw TextureFileError(texture, "cannot open it: " + impl_->system->geterror());
            entry.srgb = is_srgb(spec);
        }
        impl_->entries.push_back(std::move(entry));
    }
    // The files in memory are decoded and filtered each on a thread of its own, since a PNG
    // decodes on one core: four 4096 x 4096 textures, MIP-mapped, load in about half the time
    // on two. Their memory is no more than the texture budget charged, which counts every
    // texture's peak as if it loaded alone.
    parallel_each(impl_->entries.size(), threads, [&](std::size_t i) {
        Impl::Entry& entry = impl_->entries[i];
        if (entry.filter != TextureFilter::sat && entry.filter != TextureFilter::mipmap) return;
        LinearRows rows(scene.textures[i]);
        if (entry.filter == TextureFilter::sat)
            entry.sat = std::make_unique<SummedAreaTable>(rows);
        else
            entry.pyramid = std::make_unique<MipPyramid>(
                rows.width(), rows.height(), [&](int y, glm::vec3* row) { rows.read(y, row); });
    });
}

TextureSampler::~TextureSampler() {
    if (impl_->system) OIIO::TextureSystem::destroy(impl_->system);
}

TextureSampler::ThreadStatePtr TextureSampler::make_thread_state(int slot) const {
    ThreadStatePtr state{new ThreadState, [](ThreadState* s) { delete s; }};
    state->system = impl_->system;
    state->slot = std::max(0, slot);
    if (impl_->system) {
        state->oiio = impl_->system->create_thread_info();
        state->handles.assign(impl_->entries.size(), nullptr);
    }
    return state;
}

glm::vec3 TextureSampler::lookup(ThreadState& state, int index, glm::vec2 uv, glm::vec2 duvdx,
                                 glm::vec2 duvdy) const {
    const Impl::Entry& entry = impl_->entries[std::size_t(index)];
    // Texture space has t down the image; OBJ-style uv has v up.
    const float s = uv.x, t = 1.0f - uv.y;
    if (entry.filter == TextureFilter::sat) {
        const SummedAreaTable& sat = *entry.sat;
        const double w = sat.width(), h = sat.height();
        // The footprint's bounding box, at least one texel wide.
        const double hx = std::max(0.5, 0.5 * (std::abs(duvdx.x) + std::abs(duvdy.x)) * w);
        const double hy = std::max(0.5, 0.5 * (std::abs(duvdx.y) + std::abs(duvdy.y)) * h);
        const double cx = double(s) * w, cy = double(t) * h;
        return sat.box_mean(cx - hx, cy - hy, cx + hx, cy + hy);
    }
    if (entry.filter == TextureFilter::mipmap)
        return entry.pyramid->lookup({s, t}, {duvdx.x, -duvdx.y}, {duvdy.x, -duvdy.y});
    OIIO::TextureOpt options;
    options.swrap = OIIO::TextureOpt::WrapPeriodic;
    options.twrap = OIIO::TextureOpt::WrapPeriodic;
    // Bilinear within each MIP level: OIIO's default "smart bicubic" took 40% of the kitchen's
    // frame when magnifying, for a difference hatching hides.
    options.interpmode = OIIO::TextureOpt::InterpBilinear;
    OIIO::TextureSystem::TextureHandle*& handle = state.handles[std::size_t(index)];
    if (!handle) handle = impl_->handle_for(state, index);
    float rgb[3] = {0, 0, 0};
    impl_->system->texture(handle, state.oiio, options, s, t, duvdx.x, -duvdx.y, duvdy.x, -duvdy.y,
                           3, rgb);
    glm::vec3 c(rgb[0], rgb[1], rgb[2]);
    // Tricky: the TextureSystem filters the stored (sRGB) values; decoding after filtering is
    // close but not exact. Linear .tx files from maketx are filtered exactly.
    if (entry.srgb) c = glm::vec3(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b));
    return c;
}

void TextureSampler::lookup_lanes(ThreadState& state, int index, const TextureLanes& in,
                                  std::uint32_t lanes, float (&rgb)[3][kTextureLanes]) const {
    const Impl::Entry& entry = impl_->entries[std::size_t(index)];
    if (entry.filter == TextureFilter::mipmap) {
        static_assert(kTextureLanes == kMipLanes);
        // As in lookup(): texture space has t down the image.
        MipFootprints footprints;
        for (int i = 0; i < kTextureLanes; ++i) {
            footprints.s[i] = in.u[i], footprints.t[i] = 1.0f - in.v[i];
            footprints.dsdx[i] = in.dudx[i], footprints.dtdx[i] = -in.dvdx[i];
            footprints.dsdy[i] = in.dudy[i], footprints.dtdy[i] = -in.dvdy[i];
        }
        entry.pyramid->lookup_lanes(footprints, lanes, rgb);
        return;
    }
    for (std::uint32_t m = lanes; m; m &= m - 1) {
        const int i = std::countr_zero(m);
        const glm::vec3 c = lookup(state, index, {in.u[i], in.v[i]}, {in.dudx[i], in.dvdx[i]},
                                   {in.dudy[i], in.dvdy[i]});
        for (int k = 0; k < 3; ++k) rgb[k][i] = c[k];
    }
}

} // namespace inkgrid
