#include "radiosity/exr_image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <vector>

namespace radiosity {
namespace {

// An OpenEXR output stream into memory, so that the caller writes the file
// with every write checked (lcts::OutputFiles).
class MemoryStream : public Imf::OStream {
  public:
    MemoryStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        const auto end = m_pos + static_cast<std::size_t>(n);
        if (end > m_bytes.size()) m_bytes.resize(end);
        std::copy(c, c + n, m_bytes.begin() + static_cast<std::ptrdiff_t>(m_pos));
        m_pos = end;
    }
    uint64_t tellp() override { return m_pos; }
    void seekp(uint64_t pos) override { m_pos = static_cast<std::size_t>(pos); }
    std::string bytes() const { return m_bytes; }

  private:
    std::string m_bytes;
    std::size_t m_pos = 0;
};

}  // namespace

std::string encode_exr(const lcts::Image& image) {
    if (image.width <= 0 || image.height <= 0)
        throw std::runtime_error("cannot encode an empty image as OpenEXR");
    // One float plane per channel
    const std::size_t n = image.pixels.size();
    std::vector<float> planes(3 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) planes[c * n + i] = image.pixels[i][c];
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer frame;
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
            frame.insert(
                names[c],
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&planes[c * n]),
                           sizeof(float),
                           sizeof(float) * static_cast<std::size_t>(image.width)));
        }
        MemoryStream stream;
        {
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(frame);
            file.writePixels(image.height);
        }
        return stream.bytes();
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("cannot encode an OpenEXR image: ") +
                                 e.what());
    }
}

}  // namespace radiosity
