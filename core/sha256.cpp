#include "core/sha256.h"

#include <openssl/evp.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

namespace {

std::string toHex(const unsigned char* digest, unsigned int length) {
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
    return hex;
}

}  // namespace

std::string sha256Hex(const void* data, std::size_t size) {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    EVP_Digest(data, size, digest, &length, EVP_sha256(), nullptr);
    return toHex(digest, length);
}

std::string sha256Hex(const std::string& bytes) {
    return sha256Hex(bytes.data(), bytes.size());
}

std::string sha256OfFile(const std::filesystem::path& path, std::uint64_t offset,
                         std::uint64_t count) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(fmt::format("cannot read '{}' to hash it", path.string()));
    in.seekg(static_cast<std::streamoff>(offset));
    std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
    EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
    std::vector<char> buffer(1 << 16);
    while (in && count > 0) {
        const auto chunk =
            static_cast<std::streamsize>(std::min<std::uint64_t>(buffer.size(), count));
        in.read(buffer.data(), chunk);
        if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buffer.data(), in.gcount());
        count -= static_cast<std::uint64_t>(in.gcount());
    }
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    EVP_DigestFinal_ex(ctx.get(), digest, &length);
    return toHex(digest, length);
}

}  // namespace sdfdem
