//! The KneeRobot FMU's shared library: every FMI 2.0 and FMI 3.0 function of
//! [`knee_robot::KneeRobotFmu`] from the export layer.

fmu_export::export_fmi!(knee_robot::KneeRobotFmu);
