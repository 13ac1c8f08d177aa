// Cassandra's POMDP/MDP file format, MDP subset (A. R. Cassandra, "The POMDP file format").
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>

#include "mdnpg/tabular/detail/index.hpp"
#include "mdnpg/tabular/error.hpp"
#include "mdnpg/tabular/memory.hpp"
#include "mdnpg/tabular/model_io.hpp"
#include "mdnpg/tabular/tolerance.hpp"

namespace mdnpg::tabular {
namespace {
using detail::uz;

struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == ':') {
      out.push_back({":", line});
      ++i;
    } else {
      std::size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != ':' && text[j] != '#')
        ++j;
      out.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return out;
}

std::string printable(const std::string& s) {
  std::string o;
  for (unsigned char c : s.substr(0, 40)) o += std::isprint(c) ? static_cast<char>(c) : '?';
  return "'" + o + (s.size() > 40 ? "...'" : "'");
}

class Parser {
 public:
  Parser(const std::string& text, std::string source, int horizon)
      : t_(tokenize(text)), src_(std::move(source)), horizon_(horizon) {}

  TabularMdp parse() {
    while (p_ < t_.size()) statement();
    if (!has_discount_) fail_missing("discount");
    if (S_ == 0) fail_missing("states");
    if (A_ == 0) fail_missing("actions");
    if (rho0_.empty()) rho0_.assign(uz(S_), 1.0 / S_);  // the format's default start
    // Semantic checks here, where the line that set each entry is known (the builder repeats them).
    if (T_.empty()) fail_missing("T");
    for (int a = 0; a < A_; ++a)
      for (int s = 0; s < S_; ++s) {
        double sum = 0;
        std::string lines;
        for (int t = 0; t < S_; ++t) {
          const double p = T_[idx(a, s, t)];
          const int ln = Tline_[idx(a, s, t)];
          if (!(p >= 0.0 && p <= 1.0))
            throw InvalidInput(src_,
                               "line " + std::to_string(ln) + ": T: " + std::to_string(a) + " : " + std::to_string(s) +
                                   " : " + std::to_string(t),
                               "", format_value(p), "a probability in [0, 1]");
          sum += p;
          if (ln > 0 && lines.find(" " + std::to_string(ln) + ",") == std::string::npos)
            lines += " " + std::to_string(ln) + ",";
        }
        const double tol = tol::probability_sum(static_cast<std::size_t>(S_));
        if (!(std::abs(sum - 1.0) <= tol))
          throw InvalidInput(src_,
                             "T row (action " + std::to_string(a) + ", state " + std::to_string(s) + ")" +
                                 (lines.empty() ? std::string(" never set by a T line")
                                                : " set on line(s)" + lines.substr(0, lines.size() - 1)),
                             "", format_value(sum), "sum_s' T(s'|s,a) = 1 within " + format_value(tol));
      }
    MdpBuilder b(S_, A_, src_);
    b.field_names("T", "R");
    for (int s = 0; s < S_; ++s)
      for (int a = 0; a < A_; ++a)
        for (int t = 0; t < S_; ++t) {
          const double r = R_[idx(a, s, t)];
          // Zero-probability entries are not stored (the builder drops them): passing only the
          // others keeps a dense table of a large sparse model linear in its nonzeros.
          if (T_[idx(a, s, t)] == 0.0 && std::isfinite(r)) continue;
          b.add(s, a, t, T_[idx(a, s, t)], cost_ ? -r : r);
        }
    if (horizon_ < 1)
      throw InvalidInput(src_, "horizon", "", std::to_string(horizon_),
                         "horizon >= 1 (Cassandra files have no horizon: give one, e.g. --horizon)");
    return b.initial_distribution(rho0_).gamma(discount_).horizon(horizon_).name(src_).build();
  }

 private:
  [[noreturn]] void fail(const Token& at, const std::string& field, const std::string& constraint) {
    throw InvalidInput(src_, "line " + std::to_string(at.line) + ": " + field, "", printable(at.text), constraint);
  }
  [[noreturn]] void fail_missing(const std::string& what) {
    throw InvalidInput(src_, what + ":", "", "missing", "required in an MDP file");
  }
  bool at_colon(std::size_t k) const { return k < t_.size() && t_[k].text == ":"; }
  bool is_keyword(std::size_t k) const {
    // A statement starts with a word followed by ':' (or "start include/exclude" followed by ':').
    return k < t_.size() && at_colon(k + 1);
  }
  const Token& next(const std::string& field) {
    if (p_ >= t_.size()) {
      static const Token eof{"end of file", 0};
      Token last = t_.empty() ? eof : Token{"end of file", t_.back().line};
      throw InvalidInput(src_, "line " + std::to_string(last.line) + ": " + field, "", "end of file",
                         "more tokens (the statement is incomplete)");
    }
    return t_[p_++];
  }
  void expect_colon(const std::string& field) {
    const Token& c = next(field);
    if (c.text != ":") fail(c, field, "':'");
  }
  double num(const std::string& field) {
    const Token& k = next(field);
    char* end = nullptr;
    const double x = std::strtod(k.text.c_str(), &end);
    if (end == k.text.c_str() || *end != '\0') fail(k, field, "a number");
    if (!std::isfinite(x)) fail(k, field, "a finite number");
    return x;
  }
  int count_or_names(const std::string& field, std::map<std::string, int>& names) {
    const Token& k = next(field);
    char* end = nullptr;
    const long v = std::strtol(k.text.c_str(), &end, 10);
    if (end != k.text.c_str() && *end == '\0') {
      if (v < 1 || v > 100000) fail(k, field, "a count in 1..100000 or a list of names");
      return static_cast<int>(v);
    }
    int n = 0;
    names[k.text] = n++;
    while (p_ < t_.size() && !is_keyword(p_)) {
      if (n >= 100000) fail(t_[p_], field, "a count in 1..100000 or a list of at most 100000 names");
      if (!names.emplace(t_[p_].text, n++).second) fail(t_[p_], field, "distinct names");
      ++p_;
    }
    return n;
  }
  // Indices an id stands for: a number, a name, or '*' (all).
  std::vector<int> ids(const std::string& field, int n, const std::map<std::string, int>& names) {
    const Token& k = next(field);
    std::vector<int> r;
    if (k.text == "*") {
      for (int i = 0; i < n; ++i) r.push_back(i);
      return r;
    }
    if (auto it = names.find(k.text); it != names.end()) return {it->second};
    char* end = nullptr;
    const long v = std::strtol(k.text.c_str(), &end, 10);
    if (end == k.text.c_str() || *end != '\0' || v < 0 || v >= n)
      fail(k, field, "an index in 0.." + std::to_string(n - 1) + ", a declared name or '*'");
    return {static_cast<int>(v)};
  }
  std::size_t idx(int a, int s, int t) const { return (uz(a) * uz(S_) + uz(s)) * uz(S_) + uz(t); }
  void need_sizes(const Token& at, const std::string& field) {
    if (S_ == 0 || A_ == 0) fail(at, field, "states: and actions: declared before T:/R:/start:");
    if (T_.empty()) {
      // A fuzz finding: "states: 100000" and "actions: 100000" asked for 1e15 entries.
      require_memory(src_, 20.0 * A_ * S_ * S_,
                     "the A x S x S transition, reward and line tables, 20 bytes per entry, S = " + std::to_string(S_) +
                         ", A = " + std::to_string(A_));
      T_.assign(uz(A_) * uz(S_) * uz(S_), 0.0);
      R_.assign(T_.size(), 0.0);
      Tline_.assign(T_.size(), 0);
    }
  }

  void statement() {
    const Token& kw = next("statement");
    std::string key = kw.text;
    if ((key == "start") && p_ < t_.size() && (t_[p_].text == "include" || t_[p_].text == "exclude"))
      fail(kw, "start " + t_[p_].text, "not supported (give the start distribution explicitly)");
    if (!at_colon(p_))
      fail(kw, "statement", "a keyword followed by ':' (discount, values, states, actions, start, T, R)");
    ++p_;
    if (key == "discount") {
      discount_ = num("discount");
      has_discount_ = true;
    } else if (key == "values") {
      const Token& v = next("values");
      if (v.text == "reward")
        cost_ = false;
      else if (v.text == "cost")
        cost_ = true;
      else
        fail(v, "values", "'reward' or 'cost'");
    } else if (key == "states") {
      // Once only: the names, T, R and rho0 are sized by the first declaration (a fuzz finding:
      // a second "states:" left names whose indices the new count did not cover).
      if (S_ != 0) fail(kw, "states", "declared once");
      S_ = count_or_names("states", snames_);
    } else if (key == "actions") {
      if (A_ != 0) fail(kw, "actions", "declared once");
      A_ = count_or_names("actions", anames_);
    } else if (key == "observations" || key == "O") {
      fail(kw, key, "an MDP file (observations belong to POMDPs)");
    } else if (key == "start") {
      need_sizes(kw, "start");
      // at(), not []: an index past the end throws instead of reading (mutation 3099d2ce).
      const Token& first = t_.at(p_ < t_.size() ? p_ : t_.size() - 1);
      if (first.text == "uniform") {
        ++p_;
        rho0_.assign(uz(S_), 1.0 / S_);
      } else if (snames_.count(first.text) || (S_ > 1 && (p_ + 1 >= t_.size() || is_keyword(p_ + 1)))) {
        const auto s = ids("start", S_, snames_);
        rho0_.assign(uz(S_), 0.0);
        rho0_[uz(s.at(0))] = 1.0;
      } else {
        rho0_.resize(uz(S_));
        for (int s = 0; s < S_; ++s) rho0_[uz(s)] = num("start" + format_index({s}));
      }
    } else if (key == "T") {
      need_sizes(kw, "T");
      const auto as = ids("T: action", A_, anames_);
      if (!at_colon(p_)) {  // T: a  followed by a matrix, 'identity' or 'uniform'
        matrix_form(as, kw.line);
        return;
      }
      ++p_;
      const auto ss = ids("T: start-state", S_, snames_);
      if (!at_colon(p_)) {  // T: a : s  followed by a row
        std::vector<double> row(uz(S_));
        row_values("T", row);
        for (int a : as)
          for (int s : ss)
            for (int t = 0; t < S_; ++t) {
              T_[idx(a, s, t)] = row[uz(t)];
              Tline_[idx(a, s, t)] = kw.line;
            }
        return;
      }
      ++p_;
      const auto ts = ids("T: end-state", S_, snames_);
      const double p = num("T: probability");
      for (int a : as)
        for (int s : ss)
          for (int t : ts) {
            T_[idx(a, s, t)] = p;
            Tline_[idx(a, s, t)] = kw.line;
          }
    } else if (key == "R") {
      need_sizes(kw, "R");
      const auto as = ids("R: action", A_, anames_);
      expect_colon("R");
      const auto ss = ids("R: start-state", S_, snames_);
      expect_colon("R");
      const auto ts = ids("R: end-state", S_, snames_);
      if (at_colon(p_)) {  // optional observation field: only '*' makes sense for an MDP
        ++p_;
        const Token& o = next("R: observation");
        if (o.text != "*") fail(o, "R: observation", "'*' (an MDP has no observations)");
      }
      const double r = num("R: value");
      for (int a : as)
        for (int s : ss)
          for (int t : ts) R_[idx(a, s, t)] = r;
    } else {
      fail(kw, "statement", "one of discount, values, states, actions, start, T, R");
    }
  }
  void row_values(const std::string& field, std::vector<double>& row) {
    if (p_ < t_.size() && t_[p_].text == "uniform") {
      ++p_;
      std::fill(row.begin(), row.end(), 1.0 / S_);
      return;
    }
    for (std::size_t t = 0; t < row.size(); ++t) row[t] = num(field + format_index({static_cast<long long>(t)}));
  }
  void matrix_form(const std::vector<int>& as, int line) {
    const Token& k = t_.at(p_ < t_.size() ? p_ : t_.size() - 1);
    std::vector<double> M(uz(S_) * uz(S_), 0.0);
    if (k.text == "identity") {
      ++p_;
      for (int s = 0; s < S_; ++s) M[uz(s) * uz(S_) + uz(s)] = 1.0;
    } else if (k.text == "uniform") {
      ++p_;
      std::fill(M.begin(), M.end(), 1.0 / S_);
    } else {
      for (int s = 0; s < S_; ++s)
        for (int t = 0; t < S_; ++t) M[uz(s) * uz(S_) + uz(t)] = num("T" + format_index({s, t}));
    }
    for (int a : as)
      for (int s = 0; s < S_; ++s)
        for (int t = 0; t < S_; ++t) {
          T_[idx(a, s, t)] = M[uz(s) * uz(S_) + uz(t)];
          Tline_[idx(a, s, t)] = line;
        }
  }

  std::vector<Token> t_;
  std::size_t p_ = 0;
  std::string src_;
  int horizon_;
  int S_ = 0, A_ = 0;
  double discount_ = 0.0;
  bool has_discount_ = false, cost_ = false;
  std::map<std::string, int> snames_, anames_;
  std::vector<double> T_, R_, rho0_;
  std::vector<int> Tline_;  ///< the line of the T statement that last set each entry (0: none)
};
}  // namespace

TabularMdp parse_cassandra(const std::string& text, const std::string& source, int horizon) {
  return Parser(text, source, horizon).parse();
}

}  // namespace mdnpg::tabular
