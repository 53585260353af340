// The boundary of libfsw.so: its dynamic symbols are fsw:: names declared in include/fsw/
// (and the type information and virtual tables of the public classes), nothing else.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

std::vector<std::string> exportedSymbols() {
    const std::string cmd =
        std::string("nm -D --defined-only '") + FSW_LIBRARY_FILE + "' | c++filt";
    std::vector<std::string> out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return out;
    char line[4096];
    while (std::fgets(line, sizeof line, p)) {
        std::string s(line);
        while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
        // "ADDRESS TYPE NAME"
        const std::size_t a = s.find(' '), b = a == std::string::npos ? a : s.find(' ', a + 1);
        if (b != std::string::npos) out.push_back(s.substr(b + 1));
    }
    pclose(p);
    return out;
}

// Every identifier that appears in the public headers.
std::set<std::string> headerWords() {
    std::set<std::string> words;
    const std::regex id("[A-Za-z_][A-Za-z0-9_]*");
    for (const auto& e : std::filesystem::directory_iterator(FSW_PUBLIC_INCLUDE_DIR)) {
        std::ifstream in(e.path());
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string text = ss.str();
        for (std::sregex_iterator it(text.begin(), text.end(), id), end; it != end; ++it)
            words.insert(it->str());
    }
    return words;
}

// The declared name of a symbol: "fsw::Volume::updateRange()" -> {"Volume", "updateRange"};
// "typeinfo for fsw::Error" -> {"Error"}; operators and destructors by their class.
std::vector<std::string> namesOf(std::string sym) {
    for (const char* prefix : {"typeinfo name for ", "typeinfo for ", "vtable for ",
                               "non-virtual thunk to ", "virtual thunk to "})
        if (sym.rfind(prefix, 0) == 0) sym = sym.substr(std::strlen(prefix));
    // "[abi:cxx11]" tags are not names either.
    for (std::size_t t; (t = sym.find("[abi:")) != std::string::npos;)
        sym.erase(t, sym.find(']', t) - t + 1);
    const std::size_t paren = sym.find('(');
    std::string qualified = sym.substr(0, paren);
    // Template arguments of the name itself are not names.
    const std::size_t angle = qualified.find('<');
    if (angle != std::string::npos) qualified = qualified.substr(0, angle);
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t c = qualified.find("::", start);
        parts.push_back(qualified.substr(start, c == std::string::npos ? c : c - start));
        if (c == std::string::npos) break;
        start = c + 2;
    }
    std::vector<std::string> names;
    for (std::size_t i = 1; i < parts.size(); ++i) {  // parts[0] is "fsw"
        std::string p = parts[i];
        if (p.rfind("operator", 0) == 0 || p.rfind("~", 0) == 0) continue;
        names.push_back(p);
    }
    return names;
}

}  // namespace

TEST(Exports, OnlyThePublicApiOfNamespaceFsw) {
    const std::vector<std::string> symbols = exportedSymbols();
    ASSERT_GT(symbols.size(), 50u) << "nm found no symbols in " << FSW_LIBRARY_FILE;
    const std::set<std::string> words = headerWords();
    const std::regex fswName(
        "^((typeinfo name|typeinfo|vtable) for |(non-virtual |virtual )?thunk to )?fsw::.*");
    int checked = 0;
    for (const std::string& s : symbols) {
        if (s.rfind("_init", 0) == 0 || s.rfind("_fini", 0) == 0) continue;
        EXPECT_TRUE(std::regex_match(s, fswName)) << "exported outside namespace fsw: " << s;
        if (s.find("fsw::opencl::") != std::string::npos ||
            s.find("fsw::spectral::") != std::string::npos ||
            s.find("fsw::detail::") != std::string::npos ||
            s.find("fsw::avx2::") != std::string::npos)
            ADD_FAILURE() << "an internal namespace is exported: " << s;
        for (const std::string& n : namesOf(s)) {
            EXPECT_TRUE(words.count(n))
                << "'" << n << "' of " << s << " is declared in no public header";
            ++checked;
        }
    }
    EXPECT_GT(checked, 50);
    // The internal renderers and the research code stay inside.
    for (const std::string& s : symbols) {
        EXPECT_EQ(s.find("ClassicRenderer"), std::string::npos) << s;
        EXPECT_EQ(s.find("FourierRenderer"), std::string::npos) << s;
        EXPECT_EQ(s.find("gradientError"), std::string::npos) << s;
        EXPECT_EQ(s.find("resample2D"), std::string::npos) << s;
    }
}
