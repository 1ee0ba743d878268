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
