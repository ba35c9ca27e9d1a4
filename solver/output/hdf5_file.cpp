#include "solver/output/hdf5_file.h"

#include <hdf5.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/sha256.h"

namespace sdfdem {
namespace fs = std::filesystem;

// The header keeps hdf5.h out of every file that includes it by storing the id as int64_t.
static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 >= 1.10 is required (64-bit hid_t)");

namespace {

// Closes an HDF5 identifier when it goes out of scope, so that no early return or exception
// leaves an object open (an open object keeps the file open past H5Fclose).
class Handle {
  public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
    ~Handle() {
        if (id_ >= 0) closer_(id_);
    }
    Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle& operator=(Handle&&) = delete;
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }

  private:
    hid_t id_;
    Closer closer_;
};

// Errors are reported through exceptions; HDF5's own printing to stderr would only repeat
// them in a form users cannot act on. Automatic printing is per process in serial builds.
void silenceHdf5() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// The innermost message of HDF5's error stack ("file signature not found", "object 'x'
// doesn't exist"): the most specific, hence the most useful one. Clears the stack.
std::string hdf5Detail() {
    std::string detail;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
            if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
            return 0;
        },
        &detail);
    H5Eclear2(H5E_DEFAULT);
    return detail;
}

// "a/b" and "/a/b/" both become "/a/b"; the root stays "/".
std::string normalise(const std::string& path) {
    std::string p = (path.empty() || path[0] != '/') ? "/" + path : path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    return p;
}

// Link creation that makes missing groups on the way ("/a/b/c" creates /a and /a/b).
Handle makeLcpl() {
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    if (lcpl.valid()) H5Pset_create_intermediate_group(lcpl.get(), 1);
    return lcpl;
}

std::string joinShape(const Hdf5Shape& shape) {
    return shape.empty() ? "scalar" : fmt::format("{}", fmt::join(shape, " × "));
}

}  // namespace

// ---- files ---------------------------------------------------------------------------------

// A new file is built in memory (HDF5's core driver without a backing store) and written out
// whole by close(), through a write whose every error is checked. HDF5 writing to the disk
// itself cannot be trusted to fail cleanly: when the disk fills, HDF5 1.10 reports the error
// and then crashes flushing the dataset whose write failed (H5Dclose, H5D__flush_real).
namespace {

// Every file sdfdem writes begins with a 512-byte user block: "sdfdem-sha256 " and the SHA-256
// of the bytes after the block, then zeros. A reader checks it before HDF5 sees the file, so
// a file damaged after it was written (a bad copy, a truncation, a stray write) is refused
// with a message instead of being given to HDF5, whose reader can crash on damaged metadata.
constexpr hsize_t kChecksumBlock = 512;
constexpr std::string_view kChecksumTag = "sdfdem-sha256 ";

// The file's bytes: the user block (which the core driver's image leaves out: its addresses
// start after it) with the checksum of the image, then the image.
std::vector<unsigned char> withChecksum(const std::vector<unsigned char>& image) {
    std::vector<unsigned char> file(kChecksumBlock, 0);
    const std::string line =
        std::string(kChecksumTag) + sha256Hex(image.data(), image.size()) + "\n";
    std::copy(line.begin(), line.end(), file.begin());
    file.insert(file.end(), image.begin(), image.end());
    return file;
}

// Verifies a file's checksum; returns false when it has none.
bool verifyChecksum(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string block(kChecksumBlock, '\0');
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    if (in.gcount() != static_cast<std::streamsize>(kChecksumBlock) ||
        block.compare(0, kChecksumTag.size(), kChecksumTag) != 0)
        return false;
    const std::string stored = block.substr(kChecksumTag.size(), 64);
    if (sha256OfFile(path, kChecksumBlock) != stored)
        throw FileError(fmt::format("'{}' is damaged: its bytes no longer match the checksum "
                                    "sdfdem wrote with it",
                                    path.string()),
                        "the file was truncated or changed after it was written; use an "
                        "earlier copy, or rerun");
    return true;
}

// Writes the checksum of the bytes after the user block into it (a file changed in place).
void restampChecksum(const fs::path& path) {
    const std::string line = std::string(kChecksumTag) + sha256OfFile(path, kChecksumBlock) + "\n";
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.write(line.data(), static_cast<std::streamsize>(line.size()));
    f.close();
    if (!f) throw FileError(fmt::format("cannot write the checksum of '{}'", path.string()));
}

// Blanks the checksum of a file about to be changed in place; close() writes the new one.
void dropChecksum(const fs::path& path) {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    const std::string zeros(kChecksumTag.size(), '\0');
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
}

}  // namespace

Hdf5File Hdf5File::create(const fs::path& path) {
    silenceHdf5();
    // The file is built in memory and written by close(); a folder that is not there is said
    // now, before the work that fills the file.
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
        throw FileError(fmt::format("cannot create HDF5 file '{}': its folder '{}' does not exist",
                                    path.string(), folder.string()));
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (!fapl.valid() || H5Pset_fapl_core(fapl.get(), 1 << 20, /*backing_store=*/0) < 0)
        throw FileError(
            fmt::format("cannot create HDF5 file '{}' in memory: {}", path.string(), hdf5Detail()));
    // A user block (HDF5's own place for other programs' data, skipped by every HDF5 reader)
    // holds the file's checksum, written by close().
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    if (!fcpl.valid() || H5Pset_userblock(fcpl.get(), kChecksumBlock) < 0)
        throw FileError(fmt::format("cannot create HDF5 file '{}' with a user block: {}",
                                    path.string(), hdf5Detail()));
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
    if (id < 0) {
        throw FileError(
            fmt::format("cannot create HDF5 file '{}': {}", path.string(), hdf5Detail()));
    }
    Hdf5File file(path, id);
    file.inMemory_ = true;
    return file;
}

namespace {
hid_t openExisting(const fs::path& path, unsigned flags) {
    silenceHdf5();
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw FileError(fmt::format("'{}': no such file", path.string()));
    }
    if (fs::is_directory(path, ec)) {
        throw FileError(fmt::format("'{}' is a directory, not an HDF5 file", path.string()));
    }
    // H5Fis_hdf5 reads only the signature, so a text file gets a message in plain words.
    if (H5Fis_hdf5(path.c_str()) <= 0) {
        hdf5Detail();
        throw FileError(fmt::format("'{}' is not an HDF5 file", path.string()),
                        "the file may be truncated or of another format");
    }
    // sdfdem reads only files it wrote, and so only files with its checksum: HDF5 never
    // parses a file whose bytes are not exactly those written.
    if (!verifyChecksum(path))
        throw FileError(fmt::format("'{}' has no sdfdem checksum: it was not written by this "
                                    "sdfdem, or its first bytes are damaged",
                                    path.string()),
                        "use the file sdfdem wrote (a checkpoint of an earlier sdfdem version "
                        "cannot be read), or rerun");
    if (flags & H5F_ACC_RDWR) dropChecksum(path);
    const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
    if (id < 0) {
        throw FileError(fmt::format("cannot open HDF5 file '{}': {}", path.string(), hdf5Detail()),
                        "the file may be truncated, or open for writing by another program");
    }
    return id;
}
}  // namespace

Hdf5File Hdf5File::openReadOnly(const fs::path& path) {
    return Hdf5File(path, openExisting(path, H5F_ACC_RDONLY));
}

Hdf5File Hdf5File::openReadWrite(const fs::path& path) {
    Hdf5File file(path, openExisting(path, H5F_ACC_RDWR));
    file.writable_ = true;
    return file;
}

Hdf5File::~Hdf5File() {
    if (id_ < 0) return;
    H5Fclose(id_);
    if (!writable_) return;
    try {
        restampChecksum(path_);
    } catch (...) {  // a destructor does not throw; close() reports this
    }
}

Hdf5File::Hdf5File(Hdf5File&& other) noexcept
    : path_(std::move(other.path_)),
      id_(other.id_),
      inMemory_(other.inMemory_),
      writable_(other.writable_),
      deflateLevel_(other.deflateLevel_),
      compressMinRows_(other.compressMinRows_) {
    other.id_ = -1;
}

Hdf5File& Hdf5File::operator=(Hdf5File&& other) noexcept {
    if (this != &other) {
        if (id_ >= 0) H5Fclose(id_);
        if (id_ >= 0 && writable_) {
            try {
                restampChecksum(path_);
            } catch (...) {  // noexcept; close() reports this
            }
        }
        path_ = std::move(other.path_);
        id_ = other.id_;
        inMemory_ = other.inMemory_;
        writable_ = other.writable_;
        deflateLevel_ = other.deflateLevel_;
        compressMinRows_ = other.compressMinRows_;
        other.id_ = -1;
    }
    return *this;
}

namespace {

// The whole of `bytes` into `path`, every write checked (a full disk is ENOSPC here).
void writeWholeFile(const fs::path& path, const std::vector<unsigned char>& bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    bool ok = fd >= 0;
    const unsigned char* p = bytes.data();
    std::size_t left = bytes.size();
    while (ok && left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            ok = false;
            break;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    const int writeErrno = errno;
    if (fd >= 0 && ::close(fd) != 0 && ok) ok = false;
    if (!ok)
        throw FileError(fmt::format("cannot write '{}': {}", path.string(),
                                    std::strerror(left > 0 ? writeErrno : errno)),
                        "free space on the disk, or choose an output on another disk");
}

}  // namespace

void Hdf5File::close() {
    if (id_ < 0) return;
    const hid_t id = id_;
    id_ = -1;
    if (inMemory_) {
        // The image of the finished file, then the file itself.
        Handle file(id, H5Fclose);
        const ssize_t size =
            H5Fflush(id, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(id, nullptr, 0);
        std::vector<unsigned char> image(size > 0 ? static_cast<std::size_t>(size) : 0);
        if (size <= 0 || H5Fget_file_image(id, image.data(), image.size()) != size)
            throw FileError(
                fmt::format("cannot finish HDF5 file '{}': {}", path_.string(), hdf5Detail()));
        writeWholeFile(path_, withChecksum(image));
        return;
    }
    if (H5Fclose(id) < 0) {
        throw FileError(
            fmt::format("cannot close HDF5 file '{}': {}", path_.string(), hdf5Detail()));
    }
    if (writable_) restampChecksum(path_);  // the checksum of what it holds now
}

void Hdf5File::notA(const char* kind, const std::string& object) const {
    H5Eclear2(H5E_DEFAULT);  // HDF5's "not a dataset" would only repeat ours
    throw InputError(fmt::format("'{}': '{}' is not a {}", path_.string(), object, kind));
}

void Hdf5File::requireOpen(const std::string& object) const {
    silenceHdf5();
    if (id_ < 0) {
        throw InputError(
            fmt::format("'{}': file is closed (accessing '{}')", path_.string(), object));
    }
}

void Hdf5File::failWrite(const std::string& what, const std::string& object) const {
    // A write that fails is an output that cannot be written (a full disk): exit 2, not bad data.
    const std::string detail = hdf5Detail();
    throw FileError(fmt::format("'{}': {} '{}'{}", path_.string(), what, object,
                                detail.empty() ? "" : ": " + detail),
                    "free space on the disk, or choose an output on another disk");
}

void Hdf5File::fail(const std::string& what, const std::string& object) const {
    const std::string detail = hdf5Detail();
    throw InputError(fmt::format("'{}': {} '{}'{}", path_.string(), what, object,
                                 detail.empty() ? "" : ": " + detail));
}

namespace {

// True if every link on the way to `p` exists. H5Lexists fails, rather than returning false,
// when an intermediate group is missing, hence the walk.
bool linkChainExists(hid_t file, const std::string& p) {
    if (p == "/") return true;
    std::size_t pos = 0;
    while (pos != std::string::npos) {
        pos = p.find('/', pos + 1);
        const std::string prefix = p.substr(0, pos);
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
            H5Eclear2(H5E_DEFAULT);
            return false;
        }
    }
    return true;
}

}  // namespace

bool Hdf5File::exists(const std::string& path) const {
    requireOpen(path);
    const std::string p = normalise(path);
    if (p == "/") return true;
    if (!linkChainExists(id_, p)) return false;
    // Resolves soft and external links: a dangling one is an error here, i.e. not there.
    const htri_t found = H5Oexists_by_name(id_, p.c_str(), H5P_DEFAULT);
    H5Eclear2(H5E_DEFAULT);
    return found > 0;
}

std::vector<std::string> Hdf5File::children(const std::string& groupPath) const {
    requireOpen(groupPath);
    const std::string p = normalise(groupPath);
    if (!exists(p)) fail("no group", p);
    Handle group(H5Gopen2(id_, p.c_str(), H5P_DEFAULT), H5Gclose);
    if (!group.valid()) notA("group", p);
    H5G_info_t info;
    if (H5Gget_info(group.get(), &info) < 0) fail("cannot list group", p);
    std::vector<std::string> names;
    names.reserve(info.nlinks);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t size = H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                                nullptr, 0, H5P_DEFAULT);
        if (size < 0) fail("cannot list group", p);
        std::string name(static_cast<std::size_t>(size) + 1, '\0');
        H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                           name.size(), H5P_DEFAULT);
        name.resize(static_cast<std::size_t>(size));
        names.push_back(std::move(name));
    }
    std::sort(names.begin(), names.end());
    return names;
}

void Hdf5File::createExternalLink(const std::string& linkPath, const std::string& targetFile,
                                  const std::string& targetObjectPath) {
    requireOpen(linkPath);
    const std::string p = normalise(linkPath);
    if (linkChainExists(id_, p) && H5Ldelete(id_, p.c_str(), H5P_DEFAULT) < 0) {
        fail("cannot replace link", p);
    }
    Handle lcpl = makeLcpl();
    if (H5Lcreate_external(targetFile.c_str(), targetObjectPath.c_str(), id_, p.c_str(), lcpl.get(),
                           H5P_DEFAULT) < 0) {
        fail(fmt::format("cannot create an external link to '{}:{}' at", targetFile,
                         targetObjectPath),
             p);
    }
}

// ---- datasets ------------------------------------------------------------------------------

namespace {

Handle makeSpace(const Hdf5Shape& shape) {
    if (shape.empty()) return Handle(H5Screate(H5S_SCALAR), H5Sclose);
    const std::vector<hsize_t> dims(shape.begin(), shape.end());
    return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
}

std::uint64_t elementCount(const Hdf5Shape& shape) {
    std::uint64_t n = 1;
    for (std::uint64_t d : shape) n *= d;
    return n;
}

// Creation properties for a dataset of `shape`: contiguous (the default) unless compression
// is on and the dataset has at least `minRows` rows. Chunks are whole rows, about 1 MiB: big
// enough that the chunk index and zlib's start-up are negligible, small enough that reading a
// few rows (h5py slicing) does not inflate the whole dataset.
Handle datasetCreation(const Hdf5Shape& shape, hid_t fileType, int level, std::uint64_t minRows) {
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (level <= 0 || shape.empty() || shape[0] < minRows || elementCount(shape) == 0) {
        return dcpl;
    }
    const std::uint64_t rowBytes = elementCount(shape) / shape[0] * H5Tget_size(fileType);
    constexpr std::uint64_t kChunkBytes = 1 << 20;
    std::vector<hsize_t> chunk(shape.begin(), shape.end());
    chunk[0] =
        std::clamp<std::uint64_t>(kChunkBytes / std::max<std::uint64_t>(rowBytes, 1), 1, shape[0]);
    // Shuffling groups the bytes of equal significance (all exponents, then mantissas), which
    // is what lets deflate find the repetition in floating-point arrays.
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 ||
        H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), level) < 0) {
        return Handle(-1, H5Pclose);
    }
    return dcpl;
}

}  // namespace

void Hdf5File::setCompression(int level, std::uint64_t minRows) {
    SDFDEM_ASSERT(level >= 0 && level <= 9 && minRows >= 1,
                  "Hdf5File::setCompression: level 0-9, minRows >= 1");
    deflateLevel_ = level;
    compressMinRows_ = minRows;
}

void Hdf5File::writeNumbers(const std::string& path, std::int64_t memType, std::int64_t fileType,
                            const void* data, const Hdf5Shape& shape) {
    requireOpen(path);
    const std::string p = normalise(path);
    if (p == "/") fail("cannot write a dataset at the root", p);
    Handle space = makeSpace(shape);
    if (!space.valid()) fail(fmt::format("cannot make a dataspace of {} for", joinShape(shape)), p);
    if (linkChainExists(id_, p) && H5Ldelete(id_, p.c_str(), H5P_DEFAULT) < 0) {
        fail("cannot replace dataset", p);
    }
    Handle lcpl = makeLcpl();
    Handle dcpl = datasetCreation(shape, fileType, deflateLevel_, compressMinRows_);
    if (!dcpl.valid()) fail("cannot set up chunked, compressed storage for", p);
    Handle dataset(
        H5Dcreate2(id_, p.c_str(), fileType, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
        H5Dclose);
    if (!dataset.valid()) failWrite("cannot create dataset", p);
    // An empty dataset needs no write, and H5Dwrite refuses a null buffer even for 0 values.
    if (elementCount(shape) == 0) return;
    if (data == nullptr) fail("no data given for dataset", p);
    if (H5Dwrite(dataset.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
        failWrite("cannot write dataset", p);
    }
}

// Files store little-endian standard types, the same bytes on every machine we run on, and
// what h5py and ParaView expect; memory uses the native types.
void Hdf5File::writeDoubles(const std::string& path, const double* data, const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, shape);
}
void Hdf5File::writeFloats(const std::string& path, const float* data, const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, data, shape);
}
void Hdf5File::writeInt64s(const std::string& path, const std::int64_t* data,
                           const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_INT64, H5T_STD_I64LE, data, shape);
}
void Hdf5File::writeUInt64s(const std::string& path, const std::uint64_t* data,
                            const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_UINT64, H5T_STD_U64LE, data, shape);
}
void Hdf5File::writeUInt32s(const std::string& path, const std::uint32_t* data,
                            const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_UINT32, H5T_STD_U32LE, data, shape);
}
void Hdf5File::writeUInt8s(const std::string& path, const std::uint8_t* data,
                           const Hdf5Shape& shape) {
    writeNumbers(path, H5T_NATIVE_UINT8, H5T_STD_U8LE, data, shape);
}

namespace {

// A fixed-length string type; NULLPAD so that a string filling the whole width needs no
// terminator (h5py and ParaView read both paddings).
Handle fixedStringType(std::size_t size) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<std::size_t>(size, 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    return type;
}

// Reads `count` strings of `type` (fixed or variable length) from a dataset or attribute.
// `read` is H5Dread or H5Aread bound to the object.
template <typename ReadFn>
bool readStringValues(hid_t fileType, hid_t space, std::size_t count, ReadFn read,
                      std::vector<std::string>& out) {
    out.clear();
    if (count == 0) return true;
    if (H5Tis_variable_str(fileType) > 0) {
        Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(mem.get(), H5T_VARIABLE);
        std::vector<char*> buffer(count, nullptr);
        if (read(mem.get(), buffer.data()) < 0) return false;
        for (const char* s : buffer) out.emplace_back(s != nullptr ? s : "");
#if H5_VERSION_GE(1, 12, 0)
        H5Treclaim(mem.get(), space, H5P_DEFAULT, buffer.data());
#else
        H5Dvlen_reclaim(mem.get(), space, H5P_DEFAULT, buffer.data());
#endif
        return true;
    }
    const std::size_t size = H5Tget_size(fileType);
    Handle mem = fixedStringType(size);
    std::vector<char> buffer(count * size, '\0');
    if (read(mem.get(), buffer.data()) < 0) return false;
    for (std::size_t i = 0; i < count; ++i) {
        const char* s = buffer.data() + i * size;
        out.emplace_back(s, strnlen(s, size));
    }
    return true;
}

}  // namespace

void Hdf5File::writeStrings(const std::string& path, const std::vector<std::string>& values) {
    requireOpen(path);
    const std::string p = normalise(path);
    std::size_t width = 1;
    for (const std::string& v : values) width = std::max(width, v.size());
    std::vector<char> buffer(values.size() * width, '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
        std::memcpy(buffer.data() + i * width, values[i].data(), values[i].size());
    }
    Handle type = fixedStringType(width);
    writeNumbers(p, type.get(), type.get(), buffer.data(), {values.size()});
}

namespace {

// The dataset's dimensions into `shape`; false if its dataspace cannot be read.
bool datasetDims(hid_t dataset, Hdf5Shape& shape) {
    Handle space(H5Dget_space(dataset), H5Sclose);
    if (!space.valid()) return false;
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) return false;
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) {
        return false;
    }
    shape.assign(dims.begin(), dims.end());
    return true;
}

}  // namespace

Hdf5Shape Hdf5File::datasetShape(const std::string& path) const {
    requireOpen(path);
    const std::string p = normalise(path);
    if (!exists(p)) fail("no dataset", p);
    Handle dataset(H5Dopen2(id_, p.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) notA("dataset", p);
    Hdf5Shape shape;
    if (!datasetDims(dataset.get(), shape)) fail("cannot read the shape of dataset", p);
    return shape;
}

template <typename T>
std::vector<T> Hdf5File::readAs(const std::string& path, std::int64_t memType, bool integer,
                                Hdf5Shape* shapeOut) const {
    requireOpen(path);
    const std::string p = normalise(path);
    if (!exists(p)) fail("no dataset", p);
    Handle dataset(H5Dopen2(id_, p.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) notA("dataset", p);
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    const H5T_class_t typeClass = H5Tget_class(type.get());
    const H5T_class_t wanted = integer ? H5T_INTEGER : H5T_FLOAT;
    if (typeClass != wanted) {
        fail(integer ? "expected integers in dataset" : "expected floating point in dataset", p);
    }
    Hdf5Shape shape;
    if (!datasetDims(dataset.get(), shape)) fail("cannot read the shape of dataset", p);
    std::vector<T> values(static_cast<std::size_t>(elementCount(shape)));
    if (!values.empty() &&
        H5Dread(dataset.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
        fail("cannot read dataset", p);
    }
    if (shapeOut != nullptr) *shapeOut = std::move(shape);
    return values;
}

std::vector<double> Hdf5File::readDoubles(const std::string& path, Hdf5Shape* shape) const {
    return readAs<double>(path, H5T_NATIVE_DOUBLE, false, shape);
}
std::vector<float> Hdf5File::readFloats(const std::string& path, Hdf5Shape* shape) const {
    return readAs<float>(path, H5T_NATIVE_FLOAT, false, shape);
}
std::vector<std::int64_t> Hdf5File::readInt64s(const std::string& path, Hdf5Shape* shape) const {
    return readAs<std::int64_t>(path, H5T_NATIVE_INT64, true, shape);
}
std::vector<std::uint64_t> Hdf5File::readUInt64s(const std::string& path, Hdf5Shape* shape) const {
    return readAs<std::uint64_t>(path, H5T_NATIVE_UINT64, true, shape);
}
std::vector<std::uint32_t> Hdf5File::readUInt32s(const std::string& path, Hdf5Shape* shape) const {
    return readAs<std::uint32_t>(path, H5T_NATIVE_UINT32, true, shape);
}
std::vector<std::uint8_t> Hdf5File::readUInt8s(const std::string& path, Hdf5Shape* shape) const {
    return readAs<std::uint8_t>(path, H5T_NATIVE_UINT8, true, shape);
}

std::vector<std::string> Hdf5File::readStrings(const std::string& path) const {
    requireOpen(path);
    const std::string p = normalise(path);
    if (!exists(p)) fail("no dataset", p);
    Handle dataset(H5Dopen2(id_, p.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) notA("dataset", p);
    Handle type(H5Dget_type(dataset.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail("expected strings in dataset", p);
    Hdf5Shape shape;
    if (!datasetDims(dataset.get(), shape)) fail("cannot read the shape of dataset", p);
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    std::vector<std::string> values;
    const hid_t ds = dataset.get();
    auto read = [ds](hid_t mem, void* buf) {
        return H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    };
    if (!readStringValues(type.get(), space.get(), elementCount(shape), read, values)) {
        fail("cannot read dataset", p);
    }
    return values;
}

// ---- attributes ----------------------------------------------------------------------------

namespace {

// Opens the object carrying an attribute, creating a group there if nothing exists yet.
hid_t openOrCreateObject(hid_t file, const std::string& p, bool create) {
    if (create && !linkChainExists(file, p)) {
        Handle lcpl = makeLcpl();
        Handle group(H5Gcreate2(file, p.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        if (!group.valid()) return -1;
    }
    return H5Oopen(file, p.c_str(), H5P_DEFAULT);
}

}  // namespace

void Hdf5File::writeScalarAttribute(const std::string& objectPath, const std::string& name,
                                    std::int64_t memType, std::int64_t fileType,
                                    const void* value) {
    requireOpen(objectPath);
    const std::string p = normalise(objectPath);
    const std::string where = p + " @" + name;
    Handle object(openOrCreateObject(id_, p, true), H5Oclose);
    if (!object.valid()) fail("cannot open object", p);
    if (H5Aexists(object.get(), name.c_str()) > 0 && H5Adelete(object.get(), name.c_str()) < 0) {
        fail("cannot replace attribute", where);
    }
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attribute(
        H5Acreate2(object.get(), name.c_str(), fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose);
    if (!attribute.valid()) failWrite("cannot create attribute", where);
    if (H5Awrite(attribute.get(), memType, value) < 0) failWrite("cannot write attribute", where);
}

void Hdf5File::writeAttribute(const std::string& objectPath, const std::string& name,
                              double value) {
    writeScalarAttribute(objectPath, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &value);
}
void Hdf5File::writeAttribute(const std::string& objectPath, const std::string& name,
                              std::int64_t value) {
    writeScalarAttribute(objectPath, name, H5T_NATIVE_INT64, H5T_STD_I64LE, &value);
}
void Hdf5File::writeAttribute(const std::string& objectPath, const std::string& name,
                              std::uint64_t value) {
    writeScalarAttribute(objectPath, name, H5T_NATIVE_UINT64, H5T_STD_U64LE, &value);
}
void Hdf5File::writeAttribute(const std::string& objectPath, const std::string& name,
                              const std::string& value) {
    Handle type = fixedStringType(value.size());
    std::vector<char> buffer(std::max<std::size_t>(value.size(), 1), '\0');
    std::memcpy(buffer.data(), value.data(), value.size());
    writeScalarAttribute(objectPath, name, type.get(), type.get(), buffer.data());
}

bool Hdf5File::hasAttribute(const std::string& objectPath, const std::string& name) const {
    requireOpen(objectPath);
    const std::string p = normalise(objectPath);
    if (!exists(p)) return false;
    Handle object(H5Oopen(id_, p.c_str(), H5P_DEFAULT), H5Oclose);
    if (!object.valid()) fail("cannot open object", p);
    const htri_t found = H5Aexists(object.get(), name.c_str());
    if (found < 0) fail("cannot look up attribute", p + " @" + name);
    return found > 0;
}

void Hdf5File::readScalarAttribute(const std::string& objectPath, const std::string& name,
                                   std::int64_t memType, bool integer, void* value) const {
    const std::string p = normalise(objectPath);
    const std::string where = p + " @" + name;
    if (!hasAttribute(p, name)) fail("no attribute", where);
    Handle object(H5Oopen(id_, p.c_str(), H5P_DEFAULT), H5Oclose);
    Handle attribute(H5Aopen(object.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) fail("cannot open attribute", where);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (H5Tget_class(type.get()) != (integer ? H5T_INTEGER : H5T_FLOAT)) {
        fail(integer ? "expected an integer in attribute" : "expected a number in attribute",
             where);
    }
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != 1) {
        fail("expected a single value in attribute", where);
    }
    if (H5Aread(attribute.get(), memType, value) < 0) fail("cannot read attribute", where);
}

double Hdf5File::readAttributeDouble(const std::string& objectPath, const std::string& name) const {
    requireOpen(objectPath);
    double value = 0;
    readScalarAttribute(objectPath, name, H5T_NATIVE_DOUBLE, false, &value);
    return value;
}

std::int64_t Hdf5File::readAttributeInt(const std::string& objectPath,
                                        const std::string& name) const {
    requireOpen(objectPath);
    std::int64_t value = 0;
    readScalarAttribute(objectPath, name, H5T_NATIVE_INT64, true, &value);
    return value;
}

std::string Hdf5File::readAttributeString(const std::string& objectPath,
                                          const std::string& name) const {
    requireOpen(objectPath);
    const std::string p = normalise(objectPath);
    const std::string where = p + " @" + name;
    if (!hasAttribute(p, name)) fail("no attribute", where);
    Handle object(H5Oopen(id_, p.c_str(), H5P_DEFAULT), H5Oclose);
    Handle attribute(H5Aopen(object.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) fail("cannot open attribute", where);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail("expected a string in attribute", where);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != 1) {
        fail("expected a single string in attribute", where);
    }
    std::vector<std::string> values;
    const hid_t a = attribute.get();
    auto read = [a](hid_t mem, void* buf) { return H5Aread(a, mem, buf); };
    if (!readStringValues(type.get(), space.get(), 1, read, values)) {
        fail("cannot read attribute", where);
    }
    return values.front();
}

}  // namespace sdfdem
