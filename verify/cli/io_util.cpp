#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "command.hpp"
#include "mdnpg/tabular/error.hpp"

namespace mdnpg::cli {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InvalidInput(path, "output file", "", path, "a writable path");
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw InvalidInput(path, "output file", "", path, "writable to the end (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InvalidInput(path, "output file", "", path, "renamable into place");
  }
}

}  // namespace mdnpg::cli
