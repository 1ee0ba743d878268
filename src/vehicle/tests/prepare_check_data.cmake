# Copies the shipped data to DEST, adds empty transmission/control placeholders where the shipped
# reference vehicle lacks them, and derives a bad vehicle (negative test mass) from it.
file(REMOVE_RECURSE ${DEST})
file(COPY ${SOURCE}/ DESTINATION ${DEST})
foreach(name pergear.toml control.toml)
  if(NOT EXISTS ${DEST}/vehicles/reference-hev/${name})
    file(WRITE ${DEST}/vehicles/reference-hev/${name} "")
  endif()
endforeach()
file(COPY ${DEST}/vehicles/reference-hev/ DESTINATION ${DEST}/vehicles/bad-mass)
file(READ ${DEST}/vehicles/bad-mass/vehicle.toml text)
string(REPLACE "test_mass_kg = 1700.0" "test_mass_kg = -1700.0" text "${text}")
file(WRITE ${DEST}/vehicles/bad-mass/vehicle.toml "${text}")

# Broken vehicles whose fault lies in a file only a run used to read: the control calibration
# (a negative PI gain) and the transmission (a ring smaller than its sun).
file(COPY ${DEST}/vehicles/reference-hev/ DESTINATION ${DEST}/vehicles/bad-gain)
file(READ ${DEST}/vehicles/bad-gain/control.toml text)
string(REPLACE "kp_nm_per_rad_s = 2.0" "kp_nm_per_rad_s = -2.0" text "${text}")
file(WRITE ${DEST}/vehicles/bad-gain/control.toml "${text}")
file(COPY ${DEST}/vehicles/reference-hev/ DESTINATION ${DEST}/vehicles/bad-ring)
file(READ ${DEST}/vehicles/bad-ring/pergear.toml text)
string(REPLACE "z_ring = 80" "z_ring = 20" text "${text}")
file(WRITE ${DEST}/vehicles/bad-ring/pergear.toml "${text}")
