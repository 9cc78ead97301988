#set structure.spacing=1
#set start.position=[0, 0, 9]
{structure: {parts: [{procedural: sphere}, {mesh: "a b.obj", name: "x\ty"}]}, cspace: {min: [-9, -9, -9], max: [9, 9, 9]}}
