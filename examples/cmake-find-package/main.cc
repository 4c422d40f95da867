// Reads a plant file with an installed plantkit and prints its nodes and axes.
#include <iostream>

#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/reconstruct/read_plant.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: count_axes PLANT_FILE\n";
    return 2;
  }
  plantkit::PlantGraph plant;
  const plantkit::Status status =
      plantkit::ReadPlant(argv[1], plantkit::ReadPlantOptions(), &plant);
  if (!status.ok()) {
    std::cerr << status.message() << "\n";
    return 2;
  }
  plantkit::Scene scene;
  plantkit::BranchMeshSummary summary;
  if (!plantkit::BuildBranchMesh(plant, plantkit::DefaultAppleSpecies(),
                                 plantkit::BranchMeshOptions(), &scene, &summary)
           .ok())
    return 1;
  std::cout << plant.size() << " nodes, " << plant.Axes().size() << " axes, "
            << summary.num_triangles << " triangles\n";
  return 0;
}
