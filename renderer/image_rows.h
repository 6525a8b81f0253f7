// An open texture file's rows, decoded a band at a time in the order they come, so that reading a
// large texture never holds the whole file's pixels at once, and checked as they are decoded.
#pragma once

#include "renderer/scene.h"

#include <cstddef>
#include <memory>
#include <string>

#include <OpenImageIO/imageio.h>

namespace inkgrid {

/// The last line of OpenImageIO's message `text`, its most specific, for a one-line error.
std::string last_message_line(std::string text);

class ImageRows {
  public:
    /// Reads `input`'s first image (its data window: `spec.width` x `spec.height` pixels of
    /// `spec.nchannels` channels) as `type` (OpenImageIO's conversion from the file's own), in
    /// bands of about `band_bytes`: whole tile rows for a tiled file, since a tile is decoded
    /// whole.
    ImageRows(OIIO_NAMESPACE::ImageInput& input, OIIO_NAMESPACE::TypeDesc type,
              std::size_t band_bytes = std::size_t(4) << 20);

    /// Row `y` (0 is the top of the data window), its pixels' channels interleaved; valid until
    /// the next call. Rows must be asked for in order (the same row again is free). Null when
    /// the band holding it cannot be decoded or holds a texel no texture may have (not finite,
    /// or below zero: no colour is darker than black), and for every row after: problem() then
    /// says why.
    const void* row(int y);

    /// What is wrong with the file, as the end of a one-line message ("cannot decode the
    /// pixels: ...", "texel values must be finite", ...), or empty.
    const std::string& problem() const { return problem_; }

    /// The type a texture's rows are read as: an 8-bit file's own codes, which every value of is
    /// a colour and which decode through a table of 256; any other file's values as floats.
    static OIIO_NAMESPACE::TypeDesc texture_type(const OIIO_NAMESPACE::ImageSpec& spec) {
        return spec.format == OIIO_NAMESPACE::TypeDesc::UINT8 ? OIIO_NAMESPACE::TypeDesc::UINT8
                                                              : OIIO_NAMESPACE::TypeDesc::FLOAT;
    }

    /// The configuration texture files are opened with: colours as stored, not multiplied by
    /// their alpha, which OpenImageIO does by default for PNG and TIFF. So a colour texture's
    /// colours are the ones an image editor shows, and a texel a cut-out leaves out keeps the
    /// colour it was given rather than black, which filtering would smear over the leaf's edge.
    static OIIO_NAMESPACE::ImageSpec open_config() {
        OIIO_NAMESPACE::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        return config;
    }

    /// `texture`'s file opened with open_config() by the reader its extension names. Throws
    /// TextureFileError when it cannot be opened.
    static std::unique_ptr<OIIO_NAMESPACE::ImageInput> open(const Texture& texture);

    /// The memory a reader of `spec`'s image as `type` holds: one band.
    static std::size_t band_bytes_of(const OIIO_NAMESPACE::ImageSpec& spec,
                                     OIIO_NAMESPACE::TypeDesc type,
                                     std::size_t band_bytes = std::size_t(4) << 20);

  private:
    OIIO_NAMESPACE::ImageInput& input_;
    OIIO_NAMESPACE::ImageSpec spec_;
    OIIO_NAMESPACE::TypeDesc type_;
    std::size_t row_bytes_ = 0;
    int band_rows_ = 1;
    int band_begin_ = 0, band_end_ = 0; ///< the rows in `band_`, from the top of the data window
    std::unique_ptr<unsigned char[]> band_;
    std::string problem_;

    bool read_band();
    std::string band_problem() const;
};

} // namespace inkgrid
