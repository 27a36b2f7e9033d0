#include "io/json_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.hpp"

namespace rbcsph::io {

Json& Json::set(const std::string& key, Real value) { items_.emplace_back(key, value); return *this; }
Json& Json::set(const std::string& key, long long value) { items_.emplace_back(key, value); return *this; }
Json& Json::set(const std::string& key, bool value) { items_.emplace_back(key, value); return *this; }
Json& Json::set(const std::string& key, const std::string& value) { items_.emplace_back(key, value); return *this; }
Json& Json::set(const std::string& key, const std::vector<Real>& values) { items_.emplace_back(key, values); return *this; }
Json& Json::set(const std::string& key, Json object) {
    items_.emplace_back(key, std::make_shared<Json>(std::move(object)));
    return *this;
}

Json& Json::set(const std::string& key, std::vector<Json> objects) {
    items_.emplace_back(key, std::make_shared<std::vector<Json>>(std::move(objects)));
    return *this;
}

namespace {
std::string quote(const std::string& s) {
    std::string o = "\"";
    for (unsigned char c : s) {
        switch (c) {
            case '"': o += "\\\""; break;
            case '\\': o += "\\\\"; break;
            case '\n': o += "\\n"; break;
            case '\t': o += "\\t"; break;
            default:
                if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o += b; }
                else o += static_cast<char>(c);
        }
    }
    return o + "\"";
}
std::string number(Real v) {
    if (!std::isfinite(v)) return "null";
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
}  // namespace

std::string Json::dump(int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    std::string s = "{\n";
    for (std::size_t i = 0; i < items_.size(); ++i) {
        const auto& [k, v] = items_[i];
        s += pad + quote(k) + ": ";
        if (auto* r = std::get_if<Real>(&v)) s += number(*r);
        else if (auto* l = std::get_if<long long>(&v)) s += std::to_string(*l);
        else if (auto* b = std::get_if<bool>(&v)) s += *b ? "true" : "false";
        else if (auto* str = std::get_if<std::string>(&v)) s += quote(*str);
        else if (auto* arr = std::get_if<std::vector<Real>>(&v)) {
            s += "[";
            for (std::size_t j = 0; j < arr->size(); ++j) s += (j ? ", " : "") + number((*arr)[j]);
            s += "]";
        } else if (auto* objs = std::get_if<std::shared_ptr<std::vector<Json>>>(&v)) {
            s += "[";
            for (std::size_t j = 0; j < (*objs)->size(); ++j) s += (j ? ", " : "") + (**objs)[j].dump(indent + 2);
            s += "]";
        } else s += std::get<std::shared_ptr<Json>>(v)->dump(indent + 2);
        s += (i + 1 < items_.size()) ? ",\n" : "\n";
    }
    return s + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

void Json::write(const std::filesystem::path& file) const { writeFileAtomic(file, dump() + "\n"); }

void writeFileAtomic(const std::filesystem::path& file, const std::string& text) {
    const std::filesystem::path tmp = file.string() + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw UserError(tmp.string() + ": cannot create file");
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n <= 0) { ::close(fd); throw UserError(tmp.string() + ": write failed (disk full?)"); }
        done += static_cast<std::size_t>(n);
    }
    ::fsync(fd);
    ::close(fd);
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw UserError(file.string() + ": cannot rename temporary file: " + ec.message());
}

}  // namespace rbcsph::io
