// Campaign files: the bad-input corpus, the schema kept in step with the parser, normalisation and hash.
#include <catch2/catch.hpp>

#include <set>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/line.hpp"
#include "campaigns/run/runner.hpp"
#include "psd/profile_spec.hpp"
#include "psd/spectrum.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "helpers.hpp"

using namespace viaduct;
using namespace viaduct::campaigns;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path source_dir = VIADUCT_SOURCE_DIR;

// The keys an engine parser accepts, read from its own unknown-key error ("expected one of: a, b").
std::set<std::string> keys_from_unknown_key_error(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    const std::string m = e.what();
    const auto at = m.find("expected one of: ");
    REQUIRE(at != std::string::npos);
    std::set<std::string> keys;
    std::istringstream s(m.substr(at + 17));
    std::string k;
    while (std::getline(s, k, ',')) {
      while (!k.empty() && k.front() == ' ') k.erase(k.begin());
      keys.insert(k);
    }
    return keys;
  }
  FAIL("the parser accepted an unknown key");
  return {};
}

// Every object in the schema, by path ("*" for array items), with the union of its properties over
// oneOf/anyOf alternatives; $ref resolved within the document.
void walk_schema(const json& root, const json& node, const std::string& path, std::map<std::string, std::set<std::string>>& out) {
  if (node.contains("$ref")) {
    const std::string ref = node["$ref"].get<std::string>();
    REQUIRE(ref.rfind("#/", 0) == 0);
    walk_schema(root, root.at(json::json_pointer(ref.substr(1))), path, out);
    return;
  }
  if (node.contains("properties")) {
    CHECK(node.value("additionalProperties", true) == false);  // unknown keys are errors
    for (const auto& [k, v] : node["properties"].items()) {
      out[path].insert(k);
      walk_schema(root, v, path + "/" + k, out);
    }
  }
  if (node.contains("items")) walk_schema(root, node["items"], path + "/*", out);
  for (const char* alt : {"oneOf", "anyOf"})
    if (node.contains(alt))
      for (const auto& a : node[alt]) walk_schema(root, a, path, out);
}

}  // namespace

TEST_CASE("Every bad campaign file is refused with exit 2 and names the exact JSON pointer", "[campaigns][input]") {
  const fs::path bad = source_dir / "tests/campaigns/bad";
  const json expected = json::parse(campaign_test::read_file(bad / "expected.json"))["files"];
  REQUIRE(expected.size() >= 30);
  std::size_t n_files = 0;
  for (const auto& e : fs::directory_iterator(bad))
    if (e.path().extension() == ".json" && e.path().filename() != "expected.json") ++n_files;
  CHECK(n_files == expected.size());  // every file of the corpus has its expectation
  const fs::path out = campaign_test::temp_dir("bad");
  for (const auto& [file, pointer] : expected.items()) {
    INFO(file);
    const fs::path log = out / (file + ".log");
    const int status = campaign_test::run_viaduct({"run", (bad / file).string(), "-o", (out / "o").string(), "-q"}, log);
    CHECK(status == 2);
    const std::string msg = campaign_test::read_file(log);
    CHECK(msg.rfind("viaduct: input error at " + pointer.get<std::string>() + ": ", 0) == 0);
    CHECK(!fs::exists(out / "o" / "results.sqlite"));                     // refused before anything is written
    if (file != "too_many_cases.json" && file != "billion_cases.json") {  // valid until counted
      // The same pointer in-process (the validation `viaduct validate` runs).
      try {
        const Campaign c = read_campaign_file((bad / file).string());
        (void)prepare(c);
        FAIL("accepted");
      } catch (const InputError& ex) {
        CHECK((ex.pointer().empty() ? "/" : ex.pointer()) == pointer.get<std::string>());  // syntax errors: the root
      }
      CHECK(campaign_test::run_viaduct({"validate", (bad / file).string()}, log) == 2);
    }
  }
}

TEST_CASE("Too many cases are refused without --force and run with it", "[campaigns][input]") {
  const fs::path file = source_dir / "tests/campaigns/bad/too_many_cases.json";
  const json root = read_json_file(file.string());
  const Campaign c = parse_campaign(root);
  REQUIRE(count_cases(c) > static_cast<std::size_t>(c.max_cases));
  CHECK(count_cases(c) == expand_cases(c).size());
  RunOptions o;
  o.output_dir = campaign_test::temp_dir("force").string();
  o.quiet = true;
  CHECK(run_campaign_cli(root, o) == 2);
  o.force = true;
  const int status = run_campaign_cli(root, o);
  CHECK((status == 0 || status == 1));
  CHECK(campaign_test::read_csv(fs::path(o.output_dir) / "cases.csv").rows.size() == count_cases(c));
}

TEST_CASE("docs/campaign.schema.json lists exactly the keys the parsers accept", "[campaigns][schema]") {
  const json schema = json::parse(campaign_test::read_file(source_dir / "docs/campaign.schema.json"));
  CHECK(schema["properties"]["schema"]["const"] == campaign_schema);
  std::map<std::string, std::set<std::string>> in_schema;
  walk_schema(schema, schema, "", in_schema);

  // What the parsers accept: the campaign's own sections, then the MODEL.json sections it reuses.
  std::map<std::string, std::set<std::string>> accepted;
  for (const auto& [path, keys] : campaign_keys()) accepted[path] = {keys.begin(), keys.end()};
  accepted[""].insert("bridges");  // a line (campaigns/run/line.hpp): its table and its rows' columns
  accepted["/bridges"] = {"csv"};
  accepted["/bridges/*"] = {line_columns().begin(), line_columns().end()};
  accepted["/trains/*"].insert("for_bridges");         // a line's group for some bridges (line.cpp keep_groups_for)
  accepted["/trains/*/speeds"] = accepted["/speeds"];  // a group's own speeds read alike
  accepted["/trains/*/speeds/eurocode"] = accepted["/speeds/eurocode"];
  // Campaigns read a deck with torsion and its tracks (issue 40), and its width and gauge beside them.
  accepted["/bridge"] = keys_from_unknown_key_error([] {
    parse_bridge(json{{"spans_m", 10}, {"EI_Nm2", 1e9}, {"mass_kg_per_m", 1e3}, {"zzz", 1}}, "/bridge", false, true);
  });
  accepted["/bridge"].insert({"deck_width_m", "gauge_m"});
  accepted["/bridge/tracks/*"] = keys_from_unknown_key_error([] {
    parse_bridge(json{{"spans_m", 10},
                      {"EI_Nm2", 1e9},
                      {"mass_kg_per_m", 1e3},
                      {"GJ_Nm2", 1e9},
                      {"torsional_inertia_kgm2_per_m", 1e4},
                      {"tracks", {{{"eccentricity_m", 0}, {"zzz", 1}}}}},
                 "/bridge", false, true);
  });
  accepted["/bridge/supports/*"] = keys_from_unknown_key_error([] {
    parse_bridge(json{{"spans_m", 10}, {"EI_Nm2", 1e9}, {"mass_kg_per_m", 1e3}, {"supports", {{{"x_m", 0}, {"zzz", 1}}}}},
                 "/bridge");
  });
  // A viaduct's bridge (issue 39): its own keys beside the deck's, each deck's keys and its supports'.
  const json deck = {{"spans_m", 10}, {"EI_Nm2", 1e9}, {"mass_kg_per_m", 1e3}};
  const std::set<std::string> viaduct = keys_from_unknown_key_error([&] {
    parse_bridge(json{{"decks", {deck, deck}}, {"joint_gap_m", 0.1}, {"zzz", 1}}, "/bridge", true, true);
  });
  accepted["/bridge"].insert(viaduct.begin(), viaduct.end());
  json odd = deck;
  odd["zzz"] = 1;
  accepted["/bridge/decks/*"] = keys_from_unknown_key_error([&] {
    parse_bridge(json{{"decks", {deck, odd}}, {"joint_gap_m", 0.1}}, "/bridge", true, true);
  });
  json odd_support = deck;
  odd_support["supports"] = {{{"x_m", 0}, {"zzz", 1}}};
  accepted["/bridge/decks/*/supports/*"] = keys_from_unknown_key_error([&] {
    parse_bridge(json{{"decks", {deck, odd_support}}, {"joint_gap_m", 0.1}}, "/bridge", true);
  });
  // A variable cross-section (issue 39): a span's segments, on a bridge and on a deck.
  accepted["/bridge/segments/*/*"] = keys_from_unknown_key_error([] {
    parse_bridge(json{{"spans_m", 10}, {"segments", {{{{"length_m", 10}, {"EI_Nm2", 1e9}, {"mass_kg_per_m", 1e3}, {"zzz", 1}}}}}},
                 "/bridge");
  });
  accepted["/bridge/decks/*/segments/*/*"] = accepted["/bridge/segments/*/*"];
  accepted["/track"] = keys_from_unknown_key_error([] { parse_track(json{{"zzz", 1}}, "/track"); });
  accepted["/solver"] = keys_from_unknown_key_error([] { parse_solver(json{{"zzz", 1}}, "/solver"); });
  accepted["/interaction_solver"] = accepted["/solver"];
  accepted["/trains/*/trains/*/axles/*"] = keys_from_unknown_key_error([] {
    parse_axles(json::array({{{"offset_m", 0}, {"load_N", 1e5}, {"zzz", 1}}}), "/axles");
  });
  std::set<std::string> train = keys_from_unknown_key_error([] {
    parse_train(json{{"vehicles", {"manchester"}}, {"zzz", 1}}, "/train");
  });
  const std::set<std::string> library = keys_from_unknown_key_error([] {
    parse_train(json{{"library", "x.json"}, {"name", "x"}, {"zzz", 1}}, "/train");
  });
  train.insert(library.begin(), library.end());
  accepted["/trains/*/trains/*/train"] = train;
  int repeat = 1;
  accepted["/trains/*/trains/*/train/vehicles/*"] = keys_from_unknown_key_error([&] {
    parse_vehicle(json{{"zzz", 1}}, "/v", &repeat);
  });

  accepted["/bridge"].erase("loaded_track");  // a campaign loads every track in turn: refused before parse_bridge
  for (const auto& [path, keys] : accepted) {
    INFO("parser path " << path);
    REQUIRE(in_schema.count(path));
    CHECK(in_schema[path] == keys);
  }
  for (const auto& [path, keys] : in_schema) {
    INFO("schema path " << path);
    CHECK(accepted.count(path));
  }
}

TEST_CASE("The normalised campaign fills every default and re-parses to itself", "[campaigns][normalise]") {
  const std::string examples = (source_dir / "examples").string();  // the smoke campaign's limits file
  for (const json& root : {campaign_test::small_campaign(), read_json_file((source_dir / "examples/smoke.json").string())}) {
    const Campaign a = parse_campaign(root, examples);
    const Campaign b = parse_campaign(a.normalised);
    CHECK(b.normalised == a.normalised);
    CHECK(b.hash == a.hash);
    CHECK(a.hash.size() == 16);
    CHECK(a.normalised["checks"]["statistic"] == "p95");  // the documented default
    CHECK(a.normalised["solver"].contains("newmark_beta"));
    CHECK(a.normalised["interaction_solver"]["scheme"] == "bossak");  // the interaction default
    CHECK(a.normalised["interaction_solver"]["rho_infinity"] == 0.9);
    CHECK(!a.normalised["interaction_solver"].contains("newmark_gamma"));
    const auto ka = expand_cases(a), kb = expand_cases(b);
    REQUIRE(ka.size() == kb.size());
    for (std::size_t k = 0; k < ka.size(); ++k) CHECK(ka[k].key == kb[k].key);
  }
  // Writing a default explicitly is the same campaign; changing a value is another.
  json r = campaign_test::small_campaign();
  const std::string h0 = parse_campaign(r).hash;
  r["checks"]["statistic"] = "p95";
  r["checks"]["deck"] = "ballasted";
  CHECK(parse_campaign(r).hash == h0);
  r["irregularities"]["seed"] = 8;
  CHECK(parse_campaign(r).hash != h0);
}

TEST_CASE("A library train's contents are part of the campaign: an edited file is another campaign", "[campaigns][normalise]") {
  const fs::path dir = campaign_test::temp_dir("library-hash");
  auto write_library = [&](double body_mass_kg) {
    const json lib = {
        {"trains", json::array({{{"name", "T"},
                                 {"vehicles", json::array({{{"preset", "manchester"}, {"body_mass_kg", body_mass_kg}}})}}})}};
    campaign_test::write_file(dir / "lib.json", lib.dump(1));
  };
  json r = campaign_test::small_campaign();
  r["trains"][1]["trains"] = json::array({{{"train", {{"library", "lib.json"}, {"name", "T"}}}}});
  write_library(20000.0);
  const Campaign a = parse_campaign(r, dir.string());
  // The normalised campaign holds the train itself (no file needed to re-parse it), and re-parses to itself.
  const json& spec = a.normalised["trains"][1]["trains"][0]["train"];
  CHECK(spec.contains("vehicles"));
  CHECK(!spec.contains("library"));
  const Campaign again = parse_campaign(a.normalised);
  CHECK(again.hash == a.hash);
  // Another body mass in the same file: another hash, so a store of the first refuses the second
  // (--resume, merge) instead of mixing their cases.
  write_library(40000.0);
  CHECK(parse_campaign(r, dir.string()).hash != a.hash);
}

TEST_CASE("Case keys are unique and do not depend on the order of the groups", "[campaigns][expansion]") {
  json r = campaign_test::small_campaign();
  const auto a = expand_cases(parse_campaign(r));
  CHECK(a.size() == 34);  // 2·7 modal + 2 moving-force + 2·(1 + 2·4) interaction
  std::set<std::string> ka;
  for (const auto& c : a) ka.insert(c.key);
  CHECK(ka.size() == a.size());
  std::reverse(r["trains"].begin(), r["trains"].end());
  std::set<std::string> kb;
  for (const auto& c : expand_cases(parse_campaign(r))) kb.insert(c.key);
  CHECK(ka == kb);
  // Every realisation of a random band set carries the campaign seed; the smooth rail none.
  for (const auto& c : a) CHECK(c.seed == (c.key.find("/smooth/") != std::string::npos ? 0u : 7u));
}

TEST_CASE("Every example campaign validates", "[campaigns][examples][slow]") {
  int n = 0;
  for (const auto& e : fs::directory_iterator(source_dir / "examples")) {
    if (e.path().extension() != ".json") continue;
    const json root = read_json_file(e.path().string());
    if (root.value("schema", "") != campaign_schema) continue;
    INFO(e.path().string());
    if (is_line_campaign(root)) continue;  // a line: tests/campaigns/test_line.cpp validates its bridges
    const Campaign c = read_campaign_file(e.path().string());
    CHECK_NOTHROW(prepare(c));
    CHECK(count_cases(c) <= static_cast<std::size_t>(c.max_cases));
    ++n;
  }
  CHECK(n >= 4);  // smoke, §3 speed sweep, §4.2 wavelength study, HSLM design check
}

TEST_CASE("start on_track lengthens the approach for the longest interaction train and re-parses to itself",
          "[campaigns][normalise]") {
  json r = campaign_test::small_campaign();
  const Campaign entering = parse_campaign(r);
  CHECK_FALSE(entering.start_on_track);
  CHECK_FALSE(entering.normalised.contains("start"));  // the default leaves the hash of older campaigns alone
  r["start"] = "on_track";
  const Campaign a = parse_campaign(r);
  CHECK(a.start_on_track);
  CHECK(a.hash != entering.hash);
  // The Manchester coach (21.56 m between its first and last wheel) behind a leading wheel 10 m before the
  // bridge, and the default end transition min(12 m, after/2 = 5 m).
  CHECK(a.track->approach_m == Approx(10.0 + 21.56 + 5.0).epsilon(1e-3));
  const Campaign b = parse_campaign(a.normalised);
  CHECK(b.hash == a.hash);
  CHECK(b.track->approach_m == Approx(a.track->approach_m));
  r["start"] = 1;
  try {
    (void)parse_campaign(r);
    FAIL("a numeric start was accepted");
  } catch (const InputError& e) {
    CHECK(e.pointer() == "/start");
  }
}

TEST_CASE("A campaign's irregularities and a profile SPEC that say the same thing mean the same thing", "[campaigns][psd]") {
  // One parser per concept (psd/irregularity_input.hpp, issue 21): the spectrum, bands, σ target,
  // scaling and defects of /irregularities and of `viaduct profile`'s SPEC come out equal.
  json c = read_json_file((source_dir / "examples/smoke.json").string());
  const json table = {{"table", {{0.01, 1e-5}, {0.1, 1e-7}, {1.0, 1e-9}}}};
  const json defects = {{{"type", "bump"}, {"x_m", 12.5}, {"length_m", 1.5}, {"depth_mm", 0.7}}};
  for (const json& psd_value : {json("sncf_poor"), table}) {
    for (const json& target : {json{{"sigma_mm", 0.9}}, json{{"quality", {{"en13848_class", "A"}, {"speed_kmh", 250}}}}}) {
      json irr = {{"smooth", true},
                  {"psd", psd_value},
                  {"bands", {"D1", {{"wavelength_m", {25.0, 60.0}}}}},
                  {"seed", 7},
                  {"defects", defects}};
      json spec = {{"psd", psd_value},  {"bands", {"D1", {{"wavelength_m", {25.0, 60.0}}}}},
                   {"seed", 7},         {"defects", defects},
                   {"length_m", 100.0}, {"dx_m", 0.05}};
      irr.update(target);
      spec.update(target);  // no "scaling": both default to scale_exact with a target
      c["irregularities"] = irr;
      const Campaign camp = parse_campaign(c, (source_dir / "examples").string());
      const psd::ProfileSpec ps = psd::parse_profile_spec(spec);
      INFO(irr.dump());
      CHECK(camp.irregularities.sigma_m == ps.options.target_sigma_m);
      CHECK(camp.irregularities.sigma_m > 0);
      CHECK(camp.irregularities.scaling == psd::Scaling::scale_exact);
      CHECK(ps.options.scaling == psd::Scaling::scale_exact);
      for (double n : {0.02, 0.05, 0.3})
        CHECK(psd::evaluate(camp.irregularities.spectrum, n) == psd::evaluate(ps.options.spectrum, n));
      // The campaign's second band set is the user band; the SPEC's bands are D1 and that band.
      REQUIRE(camp.irregularities.band_sets.size() == 3);  // smooth, D1, [25, 60] m
      REQUIRE(ps.options.bands.size() == 2);
      CHECK(camp.irregularities.band_sets[2].bands[0].lambda_min_m == ps.options.bands[1].lambda_min_m);
      CHECK(camp.irregularities.band_sets[2].bands[0].lambda_max_m == ps.options.bands[1].lambda_max_m);
      REQUIRE(camp.irregularities.defects.size() == 1);
      REQUIRE(ps.defects.size() == 1);
      CHECK(camp.irregularities.defects[0].shape == ps.defects[0].shape);
      CHECK(camp.irregularities.defects[0].centre_m == ps.defects[0].centre_m);
      CHECK(camp.irregularities.defects[0].length_m == ps.defects[0].length_m);
      CHECK(camp.irregularities.defects[0].depth_m == ps.defects[0].depth_m);
    }
  }
  // The same fault is refused at the same pointer with the same words in both.
  json bad_irr = c["irregularities"];
  bad_irr["quality"] = {{"en13848_class", "Z"}, {"speed_kmh", 250}};
  bad_irr.erase("sigma_mm");
  c["irregularities"] = bad_irr;
  json bad_spec = {{"psd", "sncf_poor"}, {"bands", {"D1"}}, {"seed", 7},
                   {"length_m", 100.0},  {"dx_m", 0.05},    {"quality", {{"en13848_class", "Z"}, {"speed_kmh", 250}}}};
  std::string campaign_message, spec_message;
  try {
    (void)parse_campaign(c, (source_dir / "examples").string());
  } catch (const InputError& e) {
    CHECK(e.pointer() == "/irregularities/quality/en13848_class");
    campaign_message = std::string(e.what()).substr(e.pointer().size());
  }
  try {
    (void)psd::parse_profile_spec(bad_spec);
  } catch (const InputError& e) {
    CHECK(e.pointer() == "/quality/en13848_class");
    spec_message = std::string(e.what()).substr(e.pointer().size());
  }
  CHECK_FALSE(campaign_message.empty());
  CHECK(campaign_message == spec_message);
}
