#include "core/error.hpp"
#include "core/io/vtk_xml.hpp"
#include "data/heart_model.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace beatfield::data {
namespace {

nlohmann::json matrix_json(const IndexMatrix& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    nlohmann::json col = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.rows(); ++k) col.push_back(m(k, j));
    rows.push_back(col);
  }
  return rows;
}

IndexMatrix json_matrix(const nlohmann::json& rows, int width) {
  IndexMatrix m(width, static_cast<Eigen::Index>(rows.size()));
  for (size_t j = 0; j < rows.size(); ++j) {
    if (rows[j].size() != static_cast<size_t>(width))
      throw Error("expected " + std::to_string(width) + " node ids per entry");
    for (int k = 0; k < width; ++k) m(k, static_cast<Eigen::Index>(j)) = rows[j][k].get<int>();
  }
  return m;
}

void check_ids(const std::filesystem::path& file, const IndexMatrix& m, int n) {
  if (m.size() > 0 && (m.minCoeff() < 0 || m.maxCoeff() >= n))
    throw FileError(file, "node id outside the mechanics mesh");
}

} // namespace

void write_model(const HeartModel& model, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  TetMesh ep = model.ep;
  Eigen::RowVectorXd map(static_cast<Eigen::Index>(model.ep_to_conductor.size()));
  for (size_t i = 0; i < model.ep_to_conductor.size(); ++i)
    map[static_cast<Eigen::Index>(i)] = model.ep_to_conductor[i];
  ep.point_data["conductor_node"] = map;
  io::write_vtu(dir / "conductor.vtu", model.conductor);
  io::write_vtu(dir / "ep.vtu", ep);
  io::write_vtu(dir / "mechanics.vtu", model.mechanics);
  write_named_points(dir / "electrodes.csv", model.electrodes);
  nlohmann::json j;
  j["format"] = "beatfield-model-1";
  j["name"] = model.name;
  j["hash"] = model.hash;
  j["long_axis"] = {model.long_axis.x(), model.long_axis.y(), model.long_axis.z()};
  j["apex_mm"] = {model.apex_mm.x(), model.apex_mm.y(), model.apex_mm.z()};
  j["node_sets"] = model.node_sets;
  for (const auto& c : model.cavities) {
    nlohmann::json lids = nlohmann::json::array();
    for (const auto& rim : c.lid_rims) lids.push_back(matrix_json(rim));
    j["cavities"][c.name] = {{"wall", matrix_json(c.wall)}, {"lids", lids}};
  }
  std::ofstream out(dir / "model.json");
  out << j.dump() << '\n';
  if (!out) throw FileError(dir / "model.json", "write failed");
}

HeartModel read_model(const std::filesystem::path& dir) {
  const auto file = dir / "model.json";
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot open (is " + dir.string() + " a beatfield model folder?)");
  HeartModel model;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("format", "") != "beatfield-model-1") throw Error("not a beatfield-model-1 file");
    model.name = j.at("name");
    model.hash = j.at("hash");
    for (int k = 0; k < 3; ++k) {
      model.long_axis[k] = j.at("long_axis").at(k);
      model.apex_mm[k] = j.at("apex_mm").at(k);
    }
    model.node_sets = j.at("node_sets").get<std::map<std::string, std::vector<int>>>();
    for (const auto& [name, c] : j.at("cavities").items()) {
      Cavity cavity;
      cavity.name = name;
      cavity.wall = json_matrix(c.at("wall"), 6);
      for (const auto& lid : c.at("lids")) cavity.lid_rims.push_back(json_matrix(lid, 3));
      model.cavities.push_back(std::move(cavity));
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileError(file, e.what());
  } catch (const FileError&) {
    throw;
  } catch (const Error& e) {
    throw FileError(file, e.what());
  }
  model.conductor = io::read_vtu(dir / "conductor.vtu");
  model.ep = io::read_vtu(dir / "ep.vtu");
  model.mechanics = io::read_vtu(dir / "mechanics.vtu");
  model.electrodes = read_named_points(dir / "electrodes.csv");
  auto it = model.ep.point_data.find("conductor_node");
  if (it == model.ep.point_data.end())
    throw FileError(dir / "ep.vtu", "missing point field conductor_node");
  for (Eigen::Index i = 0; i < it->second.cols(); ++i) {
    const int n = static_cast<int>(it->second(0, i));
    if (n < 0 || n >= model.conductor.num_points())
      throw FileError(dir / "ep.vtu", "conductor_node outside the conductor");
    model.ep_to_conductor.push_back(n);
  }
  model.ep.point_data.erase(it);
  const int nm = model.mechanics.num_points();
  for (const auto& [name, nodes] : model.node_sets)
    for (int n : nodes)
      if (n < 0 || n >= nm)
        throw FileError(file, "node set " + name + ": node id outside the mechanics mesh");
  for (const auto& c : model.cavities) {
    check_ids(file, c.wall, nm);
    for (const auto& rim : c.lid_rims) check_ids(file, rim, nm);
  }
  return model;
}

} // namespace beatfield::data
