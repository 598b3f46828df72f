# Program for the rolled shell line: function calls P_C, wrapper functions P_W and
# execution functions P_E. The handling robot carries a magnetic gripper and a handheld
# camera, so it photographs every machine from its photo point, even where a camera is
# mounted; the beveling robot and the welding robot carry no camera and use the cameras
# mounted over their stations.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Move to the photo point of machine 1 and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the shell, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the magnetic gripper.
    control_device(robot, "magnetic_gripper", "on", machine_1)
    # Move to the place point of machine 2 and release the magnetic gripper.
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "magnetic_gripper", "off", machine_2)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def bevel_1(workpiece_name, machine_1, robot):
    # Photograph the beveling station with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the edge to bevel and move to its start.
    edge = detect_bevel_edge(image, workpiece_name)
    edge_path = motion_plan(robot, edge)
    move_by_path(robot, edge_path)
    # Bevel along the edge with the beveling tool.
    control_device(robot, "beveling_tool", "on", machine_1)
    bevel_along_edge(robot, edge)
    control_device(robot, "beveling_tool", "off", machine_1)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def weld_1(workpiece_name, machine_1, robot):
    # Photograph the welding table with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the weld seam and move to its start.
    seam = detect_weld_seam(image, workpiece_name)
    seam_path = motion_plan(robot, seam)
    move_by_path(robot, seam_path)
    # Weld along the seam with the welding gun.
    control_device(robot, "welding_gun", "on", machine_1)
    weld_along_seam(robot, seam)
    control_device(robot, "welding_gun", "off", machine_1)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    bevel_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    weld_1(workpiece, machine_1, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation7(operation_type, workpiece, machine_1, machine_2, robot):
    bevel_1(workpiece, machine_1, robot)


def operation8(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation9(operation_type, workpiece, machine_1, machine_2, robot):
    weld_1(workpiece, machine_1, robot)


def operation10(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


operation1("Transport", "Shell 1", "Shell rack", "Beveling station", "Handling robot")
operation2("Bevel", "Shell 1", "Beveling station", None, "Beveling robot")
operation3("Transport", "Shell 1", "Beveling station", "Seam welding table", "Handling robot")
operation4("Weld", "Shell 1", "Seam welding table", None, "Welding robot")
operation5("Transport", "Shell 1", "Seam welding table", "Outfeed conveyor", "Handling robot")
operation6("Transport", "Shell 2", "Shell rack", "Beveling station", "Handling robot")
operation7("Bevel", "Shell 2", "Beveling station", None, "Beveling robot")
operation8("Transport", "Shell 2", "Beveling station", "Seam welding table", "Handling robot")
operation9("Weld", "Shell 2", "Seam welding table", None, "Welding robot")
operation10("Transport", "Shell 2", "Seam welding table", "Outfeed conveyor", "Handling robot")
