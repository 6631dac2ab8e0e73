blockwork: 1
name: witnesses
blocks:
  - {name: b1, type: backlash, parameters: {width: 1, size: 1048576}}
  - {name: b2, type: backlash, parameters: {width: 1, size: 1048576}}
  - {name: b3, type: backlash, parameters: {width: 1, size: 1048576}}
  - {name: b4, type: backlash, parameters: {width: 1, size: 1048576}}
  - {name: b5, type: backlash, parameters: {width: 1, size: 1048576}}
  - {name: b6, type: backlash, parameters: {width: 1, size: 1048576}}
