# Which part of the plant makes the imposed open-loop walk depend on the physics step (research/experiments.py
# --only contact): scenarios/walk_imposed.yaml, 20 s after the drop, at 12, 48 and 96 substeps, as is and with one
# part of the model changed. Each case is named "<change> / <substeps>".
base: scenarios/walk_imposed.yaml
mode: inprocess
cases:
  as is / 12: {duration: 24, plant.substeps: 12}
  as is / 48: {duration: 24, plant.substeps: 48}
  as is / 96: {duration: 24, plant.substeps: 96}
  servo damping implicit / 12: {duration: 24, plant.substeps: 12, plant.servo.implicit_damping: true}
  servo damping implicit / 48: {duration: 24, plant.substeps: 48, plant.servo.implicit_damping: true}
  servo damping implicit / 96: {duration: 24, plant.substeps: 96, plant.servo.implicit_damping: true}
  contact damping 570 N s/m / 48: {duration: 24, plant.substeps: 48, plant.contact.max_damping: 570, plant.contact.dissipation: 2.9}
  contact damping 570 N s/m / 96: {duration: 24, plant.substeps: 96, plant.contact.max_damping: 570, plant.contact.dissipation: 2.9}
  contact damping 50 N s/m / 12: {duration: 24, plant.substeps: 12, plant.contact.max_damping: 50, plant.contact.dissipation: 0.4}
  contact damping 50 N s/m / 48: {duration: 24, plant.substeps: 48, plant.contact.max_damping: 50, plant.contact.dissipation: 0.4}
  tangent damping 150 N s/m / 12: {duration: 24, plant.substeps: 12, plant.contact.tangent_damping: 150}
  tangent damping 150 N s/m / 48: {duration: 24, plant.substeps: 48, plant.contact.tangent_damping: 150}
  tangent damping 150 N s/m / 96: {duration: 24, plant.substeps: 96, plant.contact.tangent_damping: 150}
  friction 1.5 / 1.4 / 12: {duration: 24, plant.substeps: 12, plant.contact.mu_static: 1.5, plant.contact.mu_dynamic: 1.4}
  friction 1.5 / 1.4 / 48: {duration: 24, plant.substeps: 48, plant.contact.mu_static: 1.5, plant.contact.mu_dynamic: 1.4}
  friction 1.5 / 1.4 / 96: {duration: 24, plant.substeps: 96, plant.contact.mu_static: 1.5, plant.contact.mu_dynamic: 1.4}
seeds: [1, 2, 3, 4]
