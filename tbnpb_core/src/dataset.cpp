#include "tbnpb_core/dataset.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace tbnpb {

void Dataset::add(const std::string& label, const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& x) {
  if (size() > 0 && u.size() != dimU()) {
    throw std::invalid_argument("sample has " + std::to_string(u.size()) + " joint values, the dataset has " +
                                std::to_string(dimU()));
  }
  if (x.size() != 3) throw std::invalid_argument("a tip has 3 coordinates");
  if (!u.allFinite() || !x.allFinite()) throw std::invalid_argument("sample contains NaN or Inf");
  int k = -1;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) k = static_cast<int>(i);
  }
  if (k < 0) {
    labels.push_back(label);
    k = static_cast<int>(labels.size()) - 1;
  }
  const Eigen::Index n = U.cols();
  U.conservativeResize(u.size(), n + 1);
  X.conservativeResize(3, n + 1);
  U.col(n) = u;
  X.col(n) = x;
  state.push_back(k);
}

void Dataset::append(const Dataset& other) {
  for (int i = 0; i < other.size(); ++i) {
    add(other.labels[static_cast<size_t>(other.state[static_cast<size_t>(i)])], other.U.col(i), other.X.col(i));
  }
  if (joint_names.empty()) joint_names = other.joint_names;
  if (frame_id.empty()) frame_id = other.frame_id;
}

std::vector<int> Dataset::counts() const {
  std::vector<int> c(labels.size(), 0);
  for (int s : state) ++c[static_cast<size_t>(s)];
  return c;
}

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool parseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size();
}

}  // namespace

void BadEntries::add(const std::string& where, const std::string& why) {
  if (count_ < 20) listed_ += "\n  " + where + ": " + why;
  ++count_;
}

void BadEntries::raiseIfAny(const std::string& path) const {
  if (count_ == 0) return;
  std::string msg = path + ": " + std::to_string(count_) + " bad " + noun_ + (count_ > 1 ? "s" : "") + listed_;
  if (count_ > 20) msg += "\n  ... and " + std::to_string(count_ - 20) + " more";
  throw DatasetError(msg);
}

Dataset readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DatasetError("cannot open dataset " + path + ": " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw DatasetError(path + " is empty (expected a header grasp,u0,...,x,y,z)");
  std::vector<std::string> header = splitCsv(line);
  for (auto& h : header) h = trim(h);
  const int n_fields = static_cast<int>(header.size());
  const int dim_u = n_fields - 4;
  bool header_ok = dim_u >= 1 && header[0] == "grasp" && header[static_cast<size_t>(n_fields - 3)] == "x" &&
                   header[static_cast<size_t>(n_fields - 2)] == "y" && header[static_cast<size_t>(n_fields - 1)] == "z";
  for (int i = 0; header_ok && i < dim_u; ++i)
    header_ok = header[static_cast<size_t>(i) + 1] == "u" + std::to_string(i);
  if (!header_ok) {
    throw DatasetError(path + " line 1: header '" + trim(line) +
                       "' is not grasp,u0,...,u{n-1},x,y,z (n >= 1 joint columns)");
  }

  Dataset data;
  BadEntries bad("row");
  int line_no = 1;
  VectorD u(dim_u), x(3);
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = splitCsv(line);
    std::string why;
    if (static_cast<int>(f.size()) != n_fields) {
      why = "has " + std::to_string(f.size()) + " fields, the header has " + std::to_string(n_fields);
    } else if (trim(f[0]).empty()) {
      why = "has an empty grasp label";
    } else {
      for (int i = 1; i < n_fields && why.empty(); ++i) {
        double v = 0;
        const std::string s = trim(f[static_cast<size_t>(i)]);
        if (!parseDouble(s, v)) {
          why = "field " + header[static_cast<size_t>(i)] + " = '" + s + "' is not a number";
        } else if (!std::isfinite(v)) {
          why = "field " + header[static_cast<size_t>(i)] + " is " + s;
        } else if (i <= dim_u) {
          u[i - 1] = v;
        } else {
          x[i - dim_u - 1] = v;
        }
      }
    }
    if (!why.empty()) {
      bad.add("line " + std::to_string(line_no), why);
      continue;
    }
    data.add(trim(f[0]), u, x);
  }
  bad.raiseIfAny(path);
  if (data.size() == 0) throw DatasetError(path + " has a header but no samples");
  return data;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp + ": " + why);
    }
    done += static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp + ": " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + why);
  }
}

void writeCsv(const Dataset& data, const std::string& path) {
  std::ostringstream out;
  out << "grasp";
  for (int i = 0; i < data.dimU(); ++i) out << ",u" << i;
  out << ",x,y,z\n" << std::setprecision(17);
  for (int n = 0; n < data.size(); ++n) {
    out << data.labels[static_cast<size_t>(data.state[static_cast<size_t>(n)])];
    for (int i = 0; i < data.dimU(); ++i) out << ',' << data.U(i, n);
    for (int i = 0; i < 3; ++i) out << ',' << data.X(i, n);
    out << '\n';
  }
  writeFileAtomically(path, out.str());
}

}  // namespace tbnpb
