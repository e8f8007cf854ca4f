#include "viewer_script.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"

#include <fmt/format.h>

namespace chiaro::viewer {

namespace {

bool isPoint(const nlohmann::json& j) {
    return j.is_array() && j.size() == 2 && j[0].is_number() && j[1].is_number();
}

/// The problem with one event, or "" when it is well formed.
std::string checkEvent(const std::string& type, const nlohmann::json& a) {
    if (type == "wait") return a.is_number_integer() && a >= 0 && a <= 100000 ? "" : "N frames";
    if (type == "key") return a.is_string() && !a.get<std::string>().empty() ? "" : "a key name";
    if (type == "scroll") return a.is_number() ? "" : "a number of clicks";
    if (type == "drag") {
        if (!a.is_object() || !isPoint(a.value("from", nlohmann::json())) ||
            !isPoint(a.value("to", nlohmann::json())))
            return "{\"from\": [x, y], \"to\": [x, y]}";
        const std::string b = a.value("button", "left");
        if (b != "left" && b != "middle" && b != "right") return "button left, middle or right";
        const nlohmann::json f = a.value("frames", nlohmann::json(10));
        return f.is_number_integer() && f >= 1 && f <= 10000 ? "" : "frames within 1..10000";
    }
    if (type == "set")
        return a.is_object() && a.contains("name") && a["name"].is_string() && a.contains("value")
                   ? ""
                   : "{\"name\": NAME, \"value\": V}";
    if (type == "resize")
        return a.is_array() && a.size() == 2 && a[0].is_number_integer() &&
                       a[1].is_number_integer() && a[0] >= 1 && a[1] >= 1 && a[0] <= 16384 &&
                       a[1] <= 16384
                   ? ""
                   : "[width, height] within 1..16384";
    if (type == "open" || type == "drop" || type == "screenshot" || type == "hdr" ||
        type == "record" || type == "play" || type == "stats" || type == "wait-file")
        return a.is_string() && !a.get<std::string>().empty() ? "" : "a file name";
    if (type == "ground-truth") return a.is_object() || a.is_boolean() ? "" : "{\"samples\": N}";
    if (type == "reload-shaders" || type == "stop" || type == "quit") return "";
    return "an unknown event";
}

} // namespace

std::vector<ScriptEvent> loadScript(const std::filesystem::path& path) {
    const std::vector<unsigned char> bytes = readInputFile(path, 16 << 20);
    const std::string text(bytes.begin(), bytes.end());
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw IoError(path, fmt::format("not JSON: {}", e.what()));
    }
    if (!j.is_array()) throw IoError(path, "a script is a JSON list of events");
    std::vector<ScriptEvent> events;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& e = j[i];
        if (!e.is_object() || e.empty())
            throw IoError(path, fmt::format("event {}: an object such as {{\"wait\": 10}}", i));
        // One key names the event; "ui" rides along with "screenshot".
        auto it = e.begin();
        if (it.key() == "ui" && e.size() > 1) ++it;
        ScriptEvent ev{it.key(), it.value()};
        for (auto k = e.begin(); k != e.end(); ++k)
            if (k.key() != "ui" && k.key() != ev.type)
                throw IoError(path, fmt::format("event {}: unexpected key '{}'", i, k.key()));
        if (e.contains("ui")) {
            if (ev.type != "screenshot" || !e["ui"].is_boolean())
                throw IoError(path,
                              fmt::format("event {}: \"ui\" is a boolean of a screenshot", i));
        }
        const std::string problem = checkEvent(ev.type, ev.args);
        if (!problem.empty())
            throw IoError(path, fmt::format("event {} ({}): expected {}", i, ev.type, problem));
        if (ev.type == "screenshot") ev.args = {{"file", ev.args}, {"ui", e.value("ui", false)}};
        events.push_back(std::move(ev));
    }
    return events;
}

} // namespace chiaro::viewer
