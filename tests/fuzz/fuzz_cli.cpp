// libFuzzer target for the `radiosity` command line. The input is split at
// newlines into argument words and parsed by the tool's own CLI11 app, every
// subcommand registered, stopped where the chosen subcommand's callback would
// start: each option check and validator runs, no command does. A parse may succeed or
// throw CLI11's errors (then the message with its suggestion is formed, as main does) or
// lcts::InputError; any other exception, a crash or a sanitizer report aborts the run
// with the input saved.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/suggest.h"

namespace {

// Thrown where the parse is complete and the callbacks would run.
struct Parsed {};

// The app whose parse ends before any callback: CLI11 calls pre_callback()
// after parsing and checking everything, before the subcommands' callbacks.
// (The callbacks themselves must stay: they own the options' storage.)
class ParseOnlyApp : public CLI::App {
  public:
    using CLI::App::App;

  private:
    void pre_callback() override { throw Parsed{}; }
};

std::vector<std::string> words(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> out(1);
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == '\n')
            out.emplace_back();
        else
            out.back() += static_cast<char>(data[i]);
    }
    return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string> args = words(data, size);
    std::vector<const char*> argv{"radiosity"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    ParseOnlyApp app{"radiosity"};
    radiosity::cmd::add_commands(app);
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const Parsed&) {
        // A command line the tool accepts.
    } catch (const CLI::Success& e) {
        // --help and --version: the text main prints, into a string.
        std::ostringstream out, err;
        app.exit(e, out, err);
    } catch (const CLI::ParseError& e) {
        // A refusal: the message main prints.
        (void)radiosity::cmd::parse_error_message(app, args, e);
    } catch (const lcts::InputError&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz target: unexpected exception: %s\n", e.what());
        std::abort();
    }
    return 0;
}
