#include "tbnpb_core/state_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "tbnpb_core/dataset.h"

namespace tbnpb {
namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// An entry for a message: bytes that are not printable as \xNN, at most 40 characters.
std::string quoted(const std::string& s) {
  std::string out;
  for (unsigned char c : s.substr(0, 40)) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    }
  }
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}

}  // namespace

std::string StateFile::serialize(const GraspingStateRecord& record) {
  if (record.p.size() == 0) throw std::invalid_argument("p is empty");
  if (!record.p.allFinite()) throw std::invalid_argument("p contains NaN or Inf: not saved");
  if (record.model_path.find('\n') != std::string::npos) throw std::invalid_argument("the model path spans lines");
  std::ostringstream out;
  out.precision(17);
  out << "# tbnpb learning node state (written atomically; read at start-up)\nmodel_path: " << record.model_path
      << "\np: [";
  for (Eigen::Index i = 0; i < record.p.size(); ++i) out << (i ? ", " : "") << record.p[i];
  out << "]\n";
  return out.str();
}

GraspingStateRecord StateFile::parse(const std::string& text, int dim_p) {
  GraspingStateRecord r;
  bool have_p = false;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (line.rfind("model_path:", 0) == 0) {
      r.model_path = trim(line.substr(line.find(':') + 1));
      continue;
    }
    if (line.rfind("p:", 0) != 0) continue;  // comments, and keys of later versions
    if (have_p) throw std::invalid_argument(where + "a second p line");
    const size_t a = line.find('['), b = line.find(']');
    if (a == std::string::npos) throw std::invalid_argument(where + "p has no '['");
    if (b == std::string::npos || b < a) throw std::invalid_argument(where + "p is cut short (no closing ']')");
    if (!trim(line.substr(b + 1)).empty()) throw std::invalid_argument(where + "text after p's closing ']'");
    const std::string body = line.substr(a + 1, b - a - 1);
    std::vector<double> v;
    if (!trim(body).empty()) {
      std::stringstream s(body);
      std::string item;
      while (std::getline(s, item, ',')) {
        const std::string t = trim(item);
        char* end = nullptr;
        errno = 0;
        const double d = std::strtod(t.c_str(), &end);
        if (t.empty() || end != t.c_str() + t.size()) {
          throw std::invalid_argument(where + "p[" + std::to_string(v.size()) + "] " + quoted(t) + " is not a number");
        }
        if (!std::isfinite(d)) throw std::invalid_argument(where + "p[" + std::to_string(v.size()) + "] is NaN or Inf");
        v.push_back(d);
      }
      if (trim(body).back() == ',') {
        throw std::invalid_argument(where + "p ends with ',': a value is missing");
      }
    }
    if (v.empty()) throw std::invalid_argument(where + "p is empty");
    r.p = Eigen::Map<const VectorD>(v.data(), static_cast<Eigen::Index>(v.size()));
    have_p = true;
  }
  if (!have_p) throw std::invalid_argument("no 'p: [...]' line (an empty or cut-short file?)");
  if (dim_p >= 0 && r.p.size() != dim_p) {
    throw std::invalid_argument("p has " + std::to_string(r.p.size()) + " values, the model's dim(p) is " +
                                std::to_string(dim_p));
  }
  return r;
}

void StateFile::save(const GraspingStateRecord& record) const { writeFileAtomically(path_, serialize(record)); }

StateFile::Loaded StateFile::load(int dim_p) const {
  Loaded out;
  struct stat st;
  if (::stat(path_.c_str(), &st) != 0 && errno == ENOENT) {
    out.status = Status::kAbsent;
    out.why = path_ + " does not exist";
    return out;
  }
  if (S_ISDIR(st.st_mode)) {
    out.status = Status::kRefused;
    out.why = path_ + " is a directory, not a state file";
    return out;
  }
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    out.status = Status::kRefused;
    out.why = "cannot read " + path_ + ": " + std::strerror(errno);
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    out.record = parse(text.str(), dim_p);
    out.status = Status::kLoaded;
  } catch (const std::invalid_argument& e) {
    out.status = Status::kRefused;
    out.why = path_ + ": " + e.what();
  }
  return out;
}

}  // namespace tbnpb
