// Writes the hostile-input corpus into DIR, one file per case, for
// run_hostile_suite.sh: for every reader, deep nesting, huge counts, huge and
// non-finite numbers, long lines, binary noise; plus special files (FIFO,
// directory, device link). Deterministic (fixed seeds). Prints one line per
// file: "<command kind> <file>", the kind telling the driver how to feed it.
//
//   make_hostile_inputs DIR
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

namespace {

std::string dir;

void Emit(const std::string& kind,
          const std::string& name,
          const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << kind << " " << path << "\n";
}

std::string Noise(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng());
  return s;
}

std::string Repeat(const std::string& unit, size_t times) {
  std::string s;
  s.reserve(unit.size() * times);
  for (size_t i = 0; i < times; ++i) s += unit;
  return s;
}

std::string Nested(int depth,
                   const std::string& open = "[",
                   const std::string& close = "]") {
  return Repeat(open, depth) + "1" + Repeat(close, depth);
}

const char kMtgHeader[] =
    "CODE:\tFORM-A\n\nCLASSES:\nSYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\t"
    "DEFINITION\n$\t0\tFREE\tFREE\tIMPLICIT\nP\t1\tCONNECTED\tFREE\tEXPLICIT\n"
    "E\t2\tNONE\tFREE\tEXPLICIT\n\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n"
    "E\tE\t<\t1\nE\tE\t+\t?\n\nFEATURES:\nNAME\tTYPE\nXX\tREAL\nYY\tREAL\n"
    "ZZ\tREAL\n\nMTG:\nENTITY-CODE\t\tXX\tYY\tZZ\n/P1\t\t0\t0\t0\n";

std::string PlyMeshHeader(const std::string& vertices,
                          const std::string& faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\n"
         "element face " +
         faces + "\nproperty list uchar int vertex_indices\nend_header\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_hostile_inputs DIR\n";
    return 2;
  }
  dir = argv[1];
  ::mkdir(dir.c_str(), 0755);

  // Binary noise under every extension a reader accepts.
  unsigned seed = 1;
  for (const char* ext : {"mtg", "txt", "json", "ply", "obj", "glb", "gltf"}) {
    Emit(std::string(ext) == "txt" || std::string(ext) == "mtg" ||
                 std::string(ext) == "json"
             ? "plant"
             : "any",
         std::string("noise.") + ext, Noise(65536, seed++));
  }
  Emit("csv", "noise.csv", Noise(65536, seed++));
  Emit("species", "noise_species.json", Noise(4096, seed++));
  Emit("plant", "empty.mtg", "");
  Emit("any", "empty.obj", "");
  Emit("csv", "empty.csv", "");

  // Deep nesting.
  Emit("species", "deep_species.json",
       "{\"name\": \"deep\", \"x\": " + Nested(200000) + "}");
  Emit("species", "deep_species_objects.json",
       "{\"name\": \"deep\", \"x\": " + Nested(200000, "{\"a\":", "}") + "}");
  Emit("plant", "deep_plant.json", "{\"nodes\": " + Nested(200000) + "}");
  Emit("any", "deep_extras.gltf",
       "{\"asset\":{\"version\":\"2.0\",\"extras\":" + Nested(200000) + "}}");
  {
    std::string nodes;
    const int n = 300000;
    for (int i = 0; i < n; ++i) {
      nodes += (i ? "," : "") + std::string("{\"children\":[") +
               (i + 1 < n ? std::to_string(i + 1) : "") + "]}";
    }
    Emit("any", "children_chain.gltf",
         "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],"
         "\"nodes\":[" +
             nodes + "]}");
    // A cycle of children.
    Emit("any", "children_cycle.gltf",
         "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],"
         "\"nodes\":[{\"children\":[1]},{\"children\":[0]}]}");
  }
  {
    // An MTG branch chain of order 20000 (each entity a branch of the last).
    std::string body = "^/E1\t\t0\t0\t1\n";
    for (int i = 2; i <= 20000; ++i)
      body +=
          "^+E" + std::to_string(i) + "\t\t0\t0\t" + std::to_string(i) + "\n";
    Emit("plant", "deep_order.mtg", kMtgHeader + body);
  }

  // Huge counts announced by headers, and huge indices.
  Emit("any", "huge_count.ply",
       PlyMeshHeader("4000000000", "4000000000") + "0 0 0\n");
  Emit("any", "huge_index.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n");
  Emit("any", "huge_accessor.gltf",
       "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":"
       "4000000000}],\"accessors\":[{\"componentType\":5126,\"count\":"
       "4000000000,\"type\":\"VEC3\"}]}");
  {
    std::string header;
    for (int c = 0; c < 300000; ++c)
      header += (c ? "," : "") + ("c" + std::to_string(c));
    Emit("csv", "wide_header.csv", header + "\n1\n");
  }
  Emit("csv", "many_rows_bad_last.csv",
       "rank,y\n" + Repeat("1,2\n", 200000) + "2,x\n");

  // Huge and non-finite numbers.
  Emit("plant", "huge_coords.txt", "# units: m\n0 0 0\n1e300 0 1\n");
  Emit("plant", "overflow_coords.txt", "# units: m\n0 0 0\n1e400 0 1\n");
  Emit("plant", "nan_coords.txt", "# units: m\n0 0 0\nnan 0 1\n");
  Emit("plant", "nan_coords.mtg",
       std::string(kMtgHeader) + "^/E1\t\tnan\t0\t1\n^<E2\t\t0\t0\t2\n");
  Emit("plant", "huge_coords.mtg",
       std::string(kMtgHeader) + "^/E1\t\t1e300\t0\t1\n^<E2\t\t0\t0\t2\n");
  Emit("plant", "huge_plant.json",
       "{\"format\":\"plantkit.plant_graph\",\"version\":1,\"units\":\"m\","
       "\"nodes\":[{\"id\":0,\"position\":[0,0,0],\"parent\":-1},{\"id\":1,"
       "\"position\":[1e300,0,1],\"parent\":0}]}");
  Emit("any", "nan_mesh.ply",
       PlyMeshHeader("3", "1") + "nan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  Emit("any", "inf_mesh.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Emit("csv", "huge_numbers.csv", "rank,y\n1,1e308\n2,1e308\n3,-1e308\n4,1\n");
  Emit("csv", "nan_numbers.csv", "rank,y\n1,nan\n2,2\n3,3\n");
  Emit("species", "bad_type_species.json",
       "{\"name\": \"x\", \"meshing\": {\"vertical_division\": \"many\"}}");
  Emit("species", "huge_species.json",
       "{\"name\": \"x\", \"meshing\": {\"vertical_division\": 1e300}}");

  Emit("plant", "no_coordinates.mtg",
       std::string(kMtgHeader) + "^/E1\t\t\t\t\n^<E2\t\t\t\t\n^+E3\t\t\t\t\n");

  // Long lines.
  Emit("plant", "long_unit_comment.mtg",
       "#" + Repeat("unitunit ", 200000) + "\n" + kMtgHeader +
           "^/E1\t\t0\t0\t1\n");
  Emit("plant", "long_line.txt", "# units: m\n" + Repeat("1", 10 << 20) + "\n");
  Emit("csv", "long_cell.csv", "rank,y\n1," + Repeat("x", 10 << 20) + "\n");
  Emit("any", "long_line.obj", "v 0 0 0 " + Repeat("0", 10 << 20) + "\n");

  // Special files: a FIFO, a directory, a link to a device, under plant and
  // mesh names (the driver also uses the FIFO and the directory as outputs).
  ::mkfifo((dir + "/fifo.mtg").c_str(), 0600);
  std::cout << "plant " << dir << "/fifo.mtg\n";
  ::mkfifo((dir + "/fifo.glb").c_str(), 0600);
  std::cout << "any " << dir << "/fifo.glb\n";
  ::mkdir((dir + "/directory.mtg").c_str(), 0755);
  std::cout << "plant " << dir << "/directory.mtg\n";
  ::unlink((dir + "/zero.obj").c_str());
  if (::symlink("/dev/zero", (dir + "/zero.obj").c_str()) == 0)
    std::cout << "any " << dir << "/zero.obj\n";
  // A glTF whose buffer URI is the FIFO, an OBJ whose mtllib is a directory.
  Emit("any", "fifo_buffer.gltf",
       "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"fifo.glb\","
       "\"byteLength\":12}]}");
  Emit("any", "dir_mtllib.obj",
       "mtllib directory.mtg\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  return 0;
}
