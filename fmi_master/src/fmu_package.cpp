#include "adas/fmi/fmu_package.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <memory>
#include <system_error>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <zip.h>

#include "adas/core/error.h"

namespace fs = std::filesystem;

namespace adas::fmi {

namespace {

/// Why an archive entry name is unsafe to extract, or nothing when it is fine. Entries must stay inside the
/// destination ("zip slip"): no absolute paths, no `..`, nothing a Windows tool would read as a root.
std::optional<std::string> unsafe_entry(std::string_view name)
{
    if (name.empty()) return "it has an empty name";
    if (name.find('\\') != std::string_view::npos) return "it contains a backslash";
    if (name.front() == '/') return "it is an absolute path";
    if (name.size() >= 2 && name[1] == ':' && std::isalpha(static_cast<unsigned char>(name[0])))
        return "it starts with a drive letter";
    std::size_t begin = 0;
    while (begin <= name.size()) {
        std::size_t end = name.find('/', begin);
        if (end == std::string_view::npos) end = name.size();
        if (name.substr(begin, end - begin) == "..") return "it contains a '..' path component";
        begin = end + 1;
    }
    return std::nullopt;
}

/// Why an entry is not a plain file or directory (a symbolic link, a device, a FIFO, ... recorded by a Unix zip
/// tool in the external attributes), or nothing. A link in an FMU could point anywhere on the host, so none is
/// extracted, not even as the text file a naive extractor would write.
std::optional<std::string> special_entry(zip_t* z, zip_uint64_t index)
{
    zip_uint8_t opsys = 0;
    zip_uint32_t attributes = 0;
    if (zip_file_get_external_attributes(z, index, 0, &opsys, &attributes) != 0 || opsys != ZIP_OPSYS_UNIX)
        return std::nullopt;
    const unsigned type = (attributes >> 16) & S_IFMT;
    if (type == 0 || type == S_IFREG || type == S_IFDIR) return std::nullopt;
    if (type == S_IFLNK) return "it is a symbolic link";
    if (type == S_IFIFO) return "it is a FIFO";
    if (type == S_IFCHR || type == S_IFBLK) return "it is a device file";
    if (type == S_IFSOCK) return "it is a socket";
    return "it is not a regular file or directory";
}

/// Closes a libzip archive opened read-only (nothing to write back).
struct zip_closer {
    void operator()(zip_t* z) const { zip_discard(z); }
};
struct zip_file_closer {
    void operator()(zip_file_t* f) const { zip_fclose(f); }
};

/// Writes one archive entry to `out` with mode 0644, whatever permissions the archive recorded.
void extract_entry(zip_t* z, zip_uint64_t index, const std::string& entry, const fs::path& out,
                   const std::string& zip_name)
{
    std::unique_ptr<zip_file_t, zip_file_closer> in(zip_fopen_index(z, index, 0));
    if (!in)
        throw error(zip_name + ": cannot read archive entry '" + entry + "' (" + zip_strerror(z) +
                    "; the archive may be damaged)");
    // O_NOFOLLOW: we never create symlinks, but refuse to write through one should it be there.
    int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
        throw error(zip_name + ": cannot create " + out.string() + " for entry '" + entry + "' (" +
                    std::strerror(errno) + ")");
    std::vector<char> buffer(1 << 16);
    std::string failure;
    for (;;) {
        zip_int64_t n = zip_fread(in.get(), buffer.data(), buffer.size());
        if (n < 0) {
            failure = "cannot decompress archive entry '" + entry + "' (" + zip_file_strerror(in.get()) +
                      "; the archive may be damaged)";
            break;
        }
        if (n == 0) break;
        const char* p = buffer.data();
        while (n > 0) {
            ssize_t w = ::write(fd, p, static_cast<std::size_t>(n));
            if (w < 0 && errno == EINTR) continue;
            if (w < 0) {
                failure = "cannot write " + out.string() + " (" + std::strerror(errno) + ")";
                break;
            }
            p += w;
            n -= w;
        }
        if (!failure.empty()) break;
    }
    ::fchmod(fd, 0644); // independent of the umask and of what the zip says
    if (::close(fd) != 0 && failure.empty()) failure = "cannot write " + out.string() + " (" + std::strerror(errno) + ")";
    if (!failure.empty()) throw error(zip_name + ": " + failure);
}

/// Creates dest/rel level by level with mode 0755 (create_directories would apply the umask and follow a
/// symlink it met on the way; we refuse anything but a real directory).
void make_directories(const fs::path& dest, const fs::path& rel)
{
    fs::path dir = dest;
    for (const fs::path& part : rel) {
        if (part.empty() || part == ".") continue;
        dir /= part;
        const fs::file_status st = fs::symlink_status(dir);
        if (fs::is_directory(st)) continue;
        if (fs::exists(st))
            throw fs::filesystem_error("exists and is not a directory", dir,
                                       std::make_error_code(std::errc::not_a_directory));
        fs::create_directory(dir);
        fs::permissions(dir, fs::perms(0755));
    }
}

std::string read_text(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw error(file.string() + ": cannot read (" + std::strerror(errno) + ")");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

void extract_zip(const fs::path& zip, const fs::path& dest)
{
    const std::string zip_name = zip.string();
    int code = 0;
    std::unique_ptr<zip_t, zip_closer> z(zip_open(zip.c_str(), ZIP_RDONLY, &code));
    if (!z) {
        zip_error_t ze;
        zip_error_init_with_code(&ze, code);
        std::string why = zip_error_strerror(&ze);
        zip_error_fini(&ze);
        if (code == ZIP_ER_NOZIP || code == ZIP_ER_INCONS)
            throw error(zip_name + ": not a zip archive (" + why + "; an .fmu file is a zip of modelDescription.xml, "
                        "binaries/ and resources/)");
        throw error(zip_name + ": cannot open (" + why + ")");
    }
    zip_int64_t count = zip_get_num_entries(z.get(), 0);

    // Check every name before writing anything, so a refused archive leaves nothing behind.
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(count));
    for (zip_int64_t i = 0; i < count; ++i) {
        const char* name = zip_get_name(z.get(), static_cast<zip_uint64_t>(i), 0);
        if (!name) throw error(zip_name + ": cannot read entry #" + std::to_string(i) + " (" + zip_strerror(z.get()) + ")");
        if (auto why = unsafe_entry(name))
            throw error(zip_name + ": refusing archive entry '" + name + "': " + *why +
                        " (an FMU's files must stay inside the FMU; nothing was extracted)");
        if (auto why = special_entry(z.get(), static_cast<zip_uint64_t>(i)))
            throw error(zip_name + ": refusing archive entry '" + name + "': " + *why +
                        " (an FMU holds only files and directories; nothing was extracted)");
        names.emplace_back(name);
    }

    try {
        for (zip_int64_t i = 0; i < count; ++i) {
            const std::string& name = names[static_cast<std::size_t>(i)];
            const fs::path rel = fs::path(name).relative_path();
            if (name.back() == '/') {
                make_directories(dest, rel);
                continue;
            }
            make_directories(dest, rel.parent_path());
            const fs::path out = dest / rel;
            extract_entry(z.get(), static_cast<zip_uint64_t>(i), name, out, zip_name);
        }
    } catch (const fs::filesystem_error& e) {
        throw error(zip_name + ": cannot extract into " + dest.string() + " (" + e.code().message() + ": " +
                    e.path1().string() + ")");
    }
}

std::string file_uri(const fs::path& absolute)
{
    const std::string path = (absolute.is_absolute() ? absolute : fs::absolute(absolute)).generic_string();
    static const char hex[] = "0123456789ABCDEF";
    std::string uri = "file://"; // + the path's own leading '/' = file:///…
    for (unsigned char c : path) {
        // RFC 3986 unreserved characters and the path separator stay as they are.
        if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
            uri += static_cast<char>(c);
        } else {
            uri += '%';
            uri += hex[c >> 4];
            uri += hex[c & 0xF];
        }
    }
    return uri;
}

std::shared_ptr<const fmu_package> fmu_package::open(const fs::path& path)
{
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
        throw error(path.string() + ": no such file or directory (give the path of a .fmu file or of an unpacked FMU "
                    "directory)");

    // Construct first: should anything below throw, the destructor removes what was extracted.
    std::shared_ptr<fmu_package> pkg(new fmu_package());
    pkg->origin_ = path;
    if (fs::is_directory(st)) {
        pkg->root_ = fs::weakly_canonical(fs::absolute(path));
        if (!fs::is_regular_file(pkg->root_ / "modelDescription.xml"))
            throw error(path.string() + ": no modelDescription.xml in the directory (is this an unpacked FMU?)");
    } else if (fs::is_regular_file(st)) {
        std::string templ = (fs::temp_directory_path() / "adas-fmu-XXXXXX").string();
        if (!::mkdtemp(templ.data()))
            throw error(path.string() + ": cannot create a temporary directory to extract into (" +
                        std::strerror(errno) + "; check TMPDIR)");
        pkg->root_ = templ;
        pkg->owns_root_ = true;
        extract_zip(path, pkg->root_);
        if (!fs::is_regular_file(pkg->root_ / "modelDescription.xml"))
            throw error(path.string() + ": no modelDescription.xml in the archive (is this an FMU?)");
    } else {
        throw error(path.string() + ": neither a regular file nor a directory (give a .fmu file or an unpacked FMU "
                    "directory)");
    }
    // Messages name what the user gave, not the temporary directory.
    pkg->md_ = parse_model_description_text(read_text(pkg->root_ / "modelDescription.xml"),
                                            (path / "modelDescription.xml").string());
    return pkg;
}

fmu_package::~fmu_package()
{
    if (owns_root_) {
        std::error_code ec; // a destructor never throws; a leftover temp directory is the worst case
        fs::remove_all(root_, ec);
    }
}

fs::path fmu_package::binary_path() const
{
    return root_ / "binaries" / "linux64" / (md_.model_identifier + ".so");
}

std::string fmu_package::resource_uri() const { return file_uri(root_ / "resources"); }

} // namespace adas::fmi
