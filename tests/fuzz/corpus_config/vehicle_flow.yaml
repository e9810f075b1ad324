#--set front.corner=corners/strut_rear.yaml
name: v
chassis: {mass: 1400, inertia: [500, 2400, 2700], cg: [-1.3, 0, 0.5]}
wheelbase: 2.7
front: {corner: corners/macpherson_front.yaml, offset: [0, 0, 0.3]}
rear: {corner: corners/strut_rear.yaml, offset: [-2.7, 0, 0.3], driven: true}
points: {driver_seat: [-1, 0.4, 0.5]}
