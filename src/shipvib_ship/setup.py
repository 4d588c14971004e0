from glob import glob

from setuptools import find_packages, setup

package_name = 'shipvib_ship'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    # the packaged hydrodynamic databases (Capytaine netCDF), read through shipvib_ship.vessels.database_path
    package_data={package_name: ['data/*.nc']},
    include_package_data=True,
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/data', glob(package_name + '/data/*.nc')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='shipvib developers',
    maintainer_email='dev@shipvib.invalid',
    description='Ship hull, hydrostatics, wave forces and 6-DOF integrator; node ship_motion.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ship_motion = shipvib_ship.ship_motion:main',
        ],
    },
)
