// The plugin file checks: stat()/fstat() for the kind of file, libelf (elfutils) for the ELF header and
// the dynamic symbol table. Nothing here loads the file or runs any of its code.
#include "host/plugin_file.h"

#include <ar.h>
#include <fcntl.h>
#include <gelf.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hummingbird {
namespace {

// What this process can dlopen(): its own ELF class, byte order and CPU.
constexpr int kNativeClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr int kNativeData = ELFDATA2LSB;
#else
constexpr int kNativeData = ELFDATA2MSB;
#endif
#if defined(__x86_64__)
constexpr int kNativeMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kNativeMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr int kNativeMachine = EM_386;
#elif defined(__arm__)
constexpr int kNativeMachine = EM_ARM;
#elif defined(__riscv)
constexpr int kNativeMachine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr int kNativeMachine = EM_PPC64;
#elif defined(__s390x__)
constexpr int kNativeMachine = EM_S390;
#else
constexpr int kNativeMachine = EM_NONE;  // Unknown here: the CPU is left to dlopen() to check.
#endif

std::string errno_text(int err) { return std::strerror(err); }

std::string libelf_error() {
  const char* m = elf_errmsg(-1);
  return m ? m : "unknown libelf error";
}

bool libelf_ready() {
  static const bool ready = elf_version(EV_CURRENT) != EV_NONE;
  return ready;
}

PluginFileCheck problem(PluginFileStatus status, std::string detail) {
  PluginFileCheck c;
  c.status = status;
  c.detail = std::move(detail);
  return c;
}

std::string truncated(off_t size, const std::string& what) {
  return "truncated: " + what + " lies past the end of the file (" + std::to_string(size) + " bytes)";
}

// Directory, device, FIFO or socket: the file kind in words, "" for a regular file.
std::string not_regular_kind(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Owns the descriptor and the libelf handle.
struct OpenElf {
  int fd = -1;
  Elf* elf = nullptr;
  off_t size = 0;
  ~OpenElf() {
    if (elf) elf_end(elf);
    if (fd >= 0) ::close(fd);
  }
};

// Opens `path` read-only as ELF after re-checking (fstat, no race with the stat) that it is a regular
// file. Fills *out or returns the problem.
PluginFileCheck open_elf(const std::string& path, OpenElf* out) {
  // O_NONBLOCK: a FIFO swapped in after the stat() must not hang the listing.
  out->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (out->fd < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) return problem(PluginFileStatus::kMissing, errno_text(err));
    if (err == EACCES || err == EPERM) return problem(PluginFileStatus::kUnreadable, errno_text(err));
    if (err == EISDIR) return problem(PluginFileStatus::kDirectory, "");
    return problem(PluginFileStatus::kInaccessible, errno_text(err));
  }
  struct stat st;
  if (::fstat(out->fd, &st) != 0) return problem(PluginFileStatus::kInaccessible, errno_text(errno));
  if (S_ISDIR(st.st_mode)) return problem(PluginFileStatus::kDirectory, "");
  if (!S_ISREG(st.st_mode)) return problem(PluginFileStatus::kNotRegular, not_regular_kind(st.st_mode));
  if (!libelf_ready()) return problem(PluginFileStatus::kNotLoadable, "libelf cannot be initialized");
  out->size = st.st_size;
  if (st.st_size == 0)
    return problem(PluginFileStatus::kNotLoadable, "an empty file, not an ELF shared object");
  char magic[SARMAG] = {0};
  const ssize_t got = ::pread(out->fd, magic, sizeof magic, 0);
  if (got < 0) return problem(PluginFileStatus::kUnreadable, errno_text(errno));
  if (got == SARMAG && std::memcmp(magic, ARMAG, SARMAG) == 0)
    return problem(PluginFileStatus::kNotLoadable, "an ar archive (a static library), not a shared object");
  if (got < SELFMAG || std::memcmp(magic, ELFMAG, SELFMAG) != 0)
    return problem(PluginFileStatus::kNotLoadable, "not an ELF file");
  out->elf = elf_begin(out->fd, ELF_C_READ_MMAP, nullptr);
  if (!out->elf)
    return problem(PluginFileStatus::kNotLoadable,
                   "not a readable ELF file (libelf: " + libelf_error() + ")");
  switch (elf_kind(out->elf)) {
    case ELF_K_ELF:
      break;
    case ELF_K_AR:
      return problem(PluginFileStatus::kNotLoadable, "an ar archive (a static library), not a shared object");
    default:  // The ELF magic is there (checked above), the rest of the identification is not.
      return problem(PluginFileStatus::kNotLoadable, out->size < static_cast<off_t>(EI_NIDENT)
                                                         ? truncated(out->size, "the ELF header")
                                                         : "corrupt ELF identification bytes");
  }
  return {};
}

// Whether the ELF header, the program and section header tables fit in the file: libelf reports a
// file cut short as one with no sections, which would read as "no entry point".
PluginFileCheck check_extent(const OpenElf& f) {
  GElf_Ehdr eh;
  if (!gelf_getehdr(f.elf, &eh))
    return problem(PluginFileStatus::kNotLoadable,
                   f.size < static_cast<off_t>(sizeof(Elf64_Ehdr))
                       ? truncated(f.size, "the ELF header")
                       : "corrupt ELF header (libelf: " + libelf_error() + ")");
  const auto size = static_cast<uint64_t>(f.size);
  const auto fits = [size](uint64_t off, uint64_t n, uint64_t each) {
    return off <= size && (each == 0 || n <= (size - off) / each);
  };
  if (!fits(eh.e_phoff, eh.e_phnum, eh.e_phentsize))
    return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its program header table"));
  // dlopen() maps each loadable segment from the file: one that reaches past the end of a cut-short
  // file is a SIGBUS when touched, so it is refused here.
  for (size_t i = 0; i < eh.e_phnum; ++i) {
    GElf_Phdr ph;
    if (!gelf_getphdr(f.elf, static_cast<int>(i), &ph))
      return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its program header table"));
    if (ph.p_type == PT_LOAD && !fits(ph.p_offset, ph.p_filesz, 1))
      return problem(PluginFileStatus::kNotLoadable,
                     truncated(f.size, "loadable segment " + std::to_string(i) + " (bytes " +
                                           std::to_string(ph.p_offset) + " to " +
                                           std::to_string(ph.p_offset + ph.p_filesz) + ")"));
  }
  if (eh.e_shoff != 0 && eh.e_shoff >= size)
    return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its section header table"));
  size_t shnum = 0;
  if (elf_getshdrnum(f.elf, &shnum) != 0)
    return problem(PluginFileStatus::kNotLoadable,
                   eh.e_shoff >= size ? truncated(f.size, "its section header table")
                                      : "corrupt section header table (libelf: " + libelf_error() + ")");
  if (eh.e_shoff == 0 || shnum == 0)
    return problem(PluginFileStatus::kNoEntry,
                   "it has no section headers (stripped with sstrip?), so its symbols cannot be read "
                   "without loading it");
  if (!fits(eh.e_shoff, shnum, eh.e_shentsize))
    return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its section header table"));
  return {};
}

// What a symbol must be: code (a plugin's entry point) or data (a module's version string).
enum class SymbolKind { kCode, kData };

// Why a dynamic symbol table's entry named `symbol` does not count as one defined as `kind`; "" when
// it does.
std::string why_not_defined(const GElf_Sym& sym, const char* symbol, SymbolKind kind) {
  const int bind = GELF_ST_BIND(sym.st_info), type = GELF_ST_TYPE(sym.st_info);
  if (sym.st_shndx == SHN_UNDEF) return "it only refers to '" + std::string(symbol) + "' (undefined there)";
  if (sym.st_shndx == SHN_ABS) return "its '" + std::string(symbol) + "' is an absolute symbol, not code";
  if (bind == STB_LOCAL) return "its '" + std::string(symbol) + "' is local, not exported";
  if (kind == SymbolKind::kCode && type != STT_FUNC && type != STT_GNU_IFUNC && type != STT_NOTYPE)
    return "its '" + std::string(symbol) + "' is a data symbol, not a function";
  if (kind == SymbolKind::kData && type != STT_OBJECT)
    return "its '" + std::string(symbol) + "' is not a data symbol";
  return "";
}

// Looks `symbol` up in every SHT_DYNSYM section. kOk when defined as `kind` (the entry in *found when
// given); kNoEntry or kNotLoadable otherwise.
PluginFileCheck find_defined_symbol(const OpenElf& f, const char* symbol, SymbolKind kind = SymbolKind::kCode,
                                    GElf_Sym* found = nullptr) {
  PluginFileCheck extent = check_extent(f);
  if (!extent.ok()) return extent;
  Elf* elf = f.elf;
  const size_t sym_size = gelf_fsize(elf, ELF_T_SYM, 1, EV_CURRENT);
  if (sym_size == 0)
    return problem(PluginFileStatus::kNotLoadable, "corrupt ELF header (libelf: " + libelf_error() + ")");
  bool have_dynsym = false;
  std::string found_but;  // Why a same-named entry does not count.
  Elf_Scn* scn = nullptr;
  while ((scn = elf_nextscn(elf, scn)) != nullptr) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh))
      return problem(PluginFileStatus::kNotLoadable,
                     "corrupt ELF section header (libelf: " + libelf_error() + ")");
    if (sh.sh_type != SHT_DYNSYM) continue;
    have_dynsym = true;
    if (sh.sh_offset > static_cast<uint64_t>(f.size) ||
        sh.sh_size > static_cast<uint64_t>(f.size) - sh.sh_offset)
      return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its dynamic symbol table"));
    Elf_Data* data = elf_getdata(scn, nullptr);
    if (!data)
      return problem(PluginFileStatus::kNotLoadable,
                     "truncated or corrupt dynamic symbol table (libelf: " + libelf_error() + ")");
    // Bounded by the data libelf actually mapped, not by the (possibly corrupt) header's sh_size.
    const size_t count = data->d_size / sym_size;
    for (size_t i = 1; i < count; ++i) {  // Entry 0 is the reserved null symbol.
      GElf_Sym sym;
      if (!gelf_getsym(data, static_cast<int>(i), &sym)) break;
      const char* name = elf_strptr(elf, sh.sh_link, sym.st_name);
      if (!name || std::strcmp(name, symbol) != 0) continue;
      const std::string why = why_not_defined(sym, symbol, kind);
      if (why.empty()) {
        if (found) *found = sym;
        return {};
      }
      found_but = why;
    }
  }
  if (!have_dynsym) return problem(PluginFileStatus::kNoEntry, "it has no dynamic symbol table");
  if (!found_but.empty()) return problem(PluginFileStatus::kNoEntry, found_but);
  return problem(PluginFileStatus::kNoEntry, "its dynamic symbol table does not define it");
}

}  // namespace

PluginFileCheck check_plugin_path(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) return problem(PluginFileStatus::kMissing, errno_text(err));
    return problem(PluginFileStatus::kInaccessible, errno_text(err));
  }
  if (S_ISDIR(st.st_mode)) return problem(PluginFileStatus::kDirectory, "");
  if (!S_ISREG(st.st_mode)) return problem(PluginFileStatus::kNotRegular, not_regular_kind(st.st_mode));
  return {};
}

bool exports_symbol(const std::string& path, const char* symbol, std::string* why) {
  PluginFileCheck c = check_plugin_path(path);
  OpenElf f;
  if (c.ok()) c = open_elf(path, &f);
  if (c.ok()) c = find_defined_symbol(f, symbol);
  if (why) *why = problem_reason(c, symbol);
  return c.ok();
}

namespace {

// The kind of file, then the ELF class, byte order, CPU and type of an opened candidate.
PluginFileCheck check_loadable(const std::string& path, OpenElf& f) {
  PluginFileCheck c = check_plugin_path(path);
  if (!c.ok()) return c;
  c = open_elf(path, &f);
  if (!c.ok()) return c;
  GElf_Ehdr eh;
  if (!gelf_getehdr(f.elf, &eh)) return check_extent(f);  // Says truncated or corrupt.
  const int cls = gelf_getclass(f.elf);
  if (cls != kNativeClass)
    return problem(PluginFileStatus::kNotLoadable,
                   std::string("a ") +
                       (cls == ELFCLASS32   ? "32"
                        : cls == ELFCLASS64 ? "64"
                                            : "?") +
                       "-bit ELF object; this simulator is " + (kNativeClass == ELFCLASS64 ? "64" : "32") +
                       "-bit and loads only " + (kNativeClass == ELFCLASS64 ? "64" : "32") + "-bit plugins");
  if (eh.e_ident[EI_DATA] != kNativeData)
    return problem(PluginFileStatus::kNotLoadable, "an ELF object of the other byte order");
  if (kNativeMachine != EM_NONE && eh.e_machine != kNativeMachine)
    return problem(PluginFileStatus::kNotLoadable,
                   "built for another CPU (ELF machine " + std::to_string(eh.e_machine) +
                       ", this simulator runs on machine " + std::to_string(kNativeMachine) + ")");
  if (eh.e_type != ET_DYN)
    return problem(PluginFileStatus::kNotLoadable,
                   eh.e_type == ET_EXEC ? "an ELF executable, not a shared object"
                   : eh.e_type == ET_REL
                       ? "an ELF object file (.o), not a shared object; link it with -shared"
                   : eh.e_type == ET_CORE ? "an ELF core dump, not a shared object"
                                          : "an ELF file that is not a shared object");
  return check_extent(f);
}

// The bytes of the data symbol `sym` as the file holds them (its section's file offset plus the
// symbol's offset in that section), up to the first NUL. kNotLoadable when they are not in the file.
PluginFileCheck read_symbol_text(const OpenElf& f, const GElf_Sym& sym, std::string* value) {
  Elf_Scn* scn = elf_getscn(f.elf, sym.st_shndx);
  GElf_Shdr sh;
  if (!scn || !gelf_getshdr(scn, &sh))
    return problem(PluginFileStatus::kNotLoadable,
                   "corrupt ELF section header (libelf: " + libelf_error() + ")");
  const auto size = static_cast<uint64_t>(f.size);
  if (sh.sh_type == SHT_NOBITS || sym.st_value < sh.sh_addr || sym.st_value - sh.sh_addr > sh.sh_size ||
      sym.st_size > sh.sh_size - (sym.st_value - sh.sh_addr))
    return problem(PluginFileStatus::kNotLoadable, "its version symbol lies outside its section");
  const uint64_t off = sh.sh_offset + (sym.st_value - sh.sh_addr);
  if (off > size || sym.st_size > size - off)
    return problem(PluginFileStatus::kNotLoadable, truncated(f.size, "its version symbol"));
  std::string bytes(sym.st_size, '\0');
  if (::pread(f.fd, bytes.data(), bytes.size(), static_cast<off_t>(off)) !=
      static_cast<ssize_t>(bytes.size()))
    return problem(PluginFileStatus::kUnreadable, errno_text(errno));
  *value = bytes.substr(0, bytes.find('\0'));
  return {};
}

}  // namespace

PluginFileCheck check_plugin_file(const std::string& path, const char* symbol) {
  OpenElf f;
  const PluginFileCheck c = check_loadable(path, f);
  return c.ok() ? find_defined_symbol(f, symbol) : c;
}

PluginFileCheck read_string_symbol(const std::string& path, const char* symbol, std::string* value) {
  OpenElf f;
  PluginFileCheck c = check_loadable(path, f);
  GElf_Sym sym;
  if (c.ok()) c = find_defined_symbol(f, symbol, SymbolKind::kData, &sym);
  if (c.ok()) c = read_symbol_text(f, sym, value);
  return c;
}

std::string describe_problem(const PluginFileCheck& c, const char* symbol) {
  switch (c.status) {
    case PluginFileStatus::kOk:
      return "";
    case PluginFileStatus::kMissing:
      return ": no such file (" + c.detail + ")";
    case PluginFileStatus::kInaccessible:
      return " cannot be accessed: " + c.detail;
    case PluginFileStatus::kDirectory:
      return " is a directory, not a plugin file";
    case PluginFileStatus::kNotRegular:
      return " is " + c.detail + ", not a regular file";
    case PluginFileStatus::kUnreadable:
      return " cannot be read: " + c.detail;
    case PluginFileStatus::kNotLoadable:
      return " cannot be loaded: " + c.detail;
    case PluginFileStatus::kNoEntry:
      return " has no entry point '" + std::string(symbol) + "': " + c.detail +
             " (is it a Hummingbird controller? see README, \"Writing a controller\")";
  }
  return "";
}

std::string problem_reason(const PluginFileCheck& c, const char* symbol) {
  const std::string r = describe_problem(c, symbol);
  const size_t start = r.find_first_not_of(": ");
  return start == std::string::npos ? "" : r.substr(start);
}

}  // namespace hummingbird
